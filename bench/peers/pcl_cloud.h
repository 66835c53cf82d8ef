#pragma once
// Our positions as a PCL cloud, for the peer benchmarks (the copy is never timed: a PCL program
// holds its points in one already).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "core/point_cloud.h"

namespace pcan::bench {

inline pcl::PointCloud<pcl::PointXYZ>::Ptr toPclCloud(const core::PointCloud& cloud) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out->resize(cloud.pointCount());
  for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
    const auto& p = cloud.positions[i];
    (*out)[i] = pcl::PointXYZ(p.x, p.y, p.z);
  }
  return out;
}

}  // namespace pcan::bench

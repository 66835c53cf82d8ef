#include "selection/shape_selection.h"

#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

Eigen::Vector3f local(const core::PointCloud& cloud, const Eigen::Vector3d& global) {
  return (global - cloud.origin).cast<float>();
}

std::vector<std::uint32_t> sorted(std::vector<std::uint32_t> ids, const core::PointCloud& cloud) {
  sortUniqueIds(ids, cloud.pointCount());  // an octree query's: each point once
  return ids;
}

}  // namespace

std::vector<std::uint32_t> selectSphere(const spatial::Octree& tree, const core::PointCloud& cloud,
                                        const Eigen::Vector3d& centre, double radius) {
  std::vector<std::uint32_t> ids;
  if (!(radius >= 0) || !centre.allFinite()) return ids;
  tree.sphereQuery({local(cloud, centre), static_cast<float>(radius)}, ids);
  return sorted(std::move(ids), cloud);
}

std::vector<std::uint32_t> selectBox(const spatial::Octree& tree, const core::PointCloud& cloud,
                                     const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  std::vector<std::uint32_t> ids;
  if (!min.allFinite() || !max.allFinite()) return ids;
  tree.boxQuery({local(cloud, min), local(cloud, max)}, ids);
  return sorted(std::move(ids), cloud);
}

std::vector<std::uint32_t> selectOrientedBox(const spatial::Octree& tree, const core::PointCloud& cloud,
                                             const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
                                             const Eigen::Vector3d& halfExtents) {
  std::vector<std::uint32_t> ids;
  if (!centre.allFinite() || !axes.allFinite() || !halfExtents.allFinite()) return ids;
  tree.orientedBoxQuery({local(cloud, centre), axes.cast<float>(), halfExtents.cast<float>()}, ids);
  return sorted(std::move(ids), cloud);
}

}  // namespace pcan::selection

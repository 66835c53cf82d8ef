#pragma once
// Sphere, axis-aligned box and oriented box selections (issue 4, tools 2 and 3's box), in the
// global frame, through the octree. The answers are the points the shape contains, as sorted ids;
// the shapes' contains() (spatial/octree.h) define them, evaluated on the points' local float
// offsets, with the shape moved into that frame in double first.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/point_cloud.h"
#include "spatial/octree.h"

namespace pcan::selection {

// The octree must have been built over `cloud`. A negative or NaN radius, or min > max on an
// axis, selects nothing.
[[nodiscard]] std::vector<std::uint32_t> selectSphere(const spatial::Octree& tree, const core::PointCloud& cloud,
                                                      const Eigen::Vector3d& centre, double radius);
[[nodiscard]] std::vector<std::uint32_t> selectBox(const spatial::Octree& tree, const core::PointCloud& cloud,
                                                   const Eigen::Vector3d& min, const Eigen::Vector3d& max);
// axes: columns of unit length, orthogonal (right-handed or not); halfExtents along them, metres.
[[nodiscard]] std::vector<std::uint32_t> selectOrientedBox(const spatial::Octree& tree, const core::PointCloud& cloud,
                                                           const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
                                                           const Eigen::Vector3d& halfExtents);

}  // namespace pcan::selection

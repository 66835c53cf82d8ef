#pragma once
// A cylinder that needs no normals (internal to segmentation): Efficient RANSAC draws its
// cylinders from two points and their estimated normals, and on a part two or three point spacings
// across (a chair leg, 3 cm thick, seen from 3 m) those are off by 30 degrees or more, so none of
// its candidates lies on the part. Here the axis is the points' principal direction, the circle
// a least-squares (Kasa) fit of the points projected across it, and Levenberg-Marquardt
// (primitive_refit.h) then fits all seven parameters to the points.

#include <Eigen/Core>
#include <optional>
#include <span>

#include "core/primitive.h"

namespace pcan::segmentation::detail {

struct PrincipalSpread {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();     // columns: the scatter's eigenvectors, ascending
  Eigen::Vector3d variancesM2 = Eigen::Vector3d::Zero();  // their eigenvalues, ascending
};

// The scatter of the points (at least one), its axes and variances.
[[nodiscard]] PrincipalSpread principalSpread(std::span<const Eigen::Vector3d> points);

// A cylinder about the points' longest direction, refined; empty for fewer than 10 points or a
// degenerate circle (the points on a line across the axis). Points and result in one frame.
[[nodiscard]] std::optional<core::Primitive> seedCylinder(std::span<const Eigen::Vector3d> points);

}  // namespace pcan::segmentation::detail

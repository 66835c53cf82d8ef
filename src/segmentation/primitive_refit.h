#pragma once
// Least-squares refinement of a primitive (internal to segmentation): CGAL's shapes come from
// minimal samples (a sphere from two points and normals), good to a few percent; Levenberg-
// Marquardt over the point-to-surface distances (core/primitive_geometry.h) of its inliers makes
// them fits. Axis directions stay unit, a cylinder's axis point stays at the foot of the inliers'
// centroid (so the problem has no free direction), a plane is fitted in closed form.

#include <Eigen/Core>
#include <span>

#include "core/primitive.h"

namespace pcan::segmentation::detail {

// Returns the refined primitive (the input when it cannot do better); points in the primitive's frame.
[[nodiscard]] core::Primitive refitPrimitive(const core::Primitive& start, std::span<const Eigen::Vector3d> points,
                                             int iterations = 30);

// Mean squared distance of the points to the primitive's surface.
[[nodiscard]] double meanSquaredDistance(const core::Primitive& primitive, std::span<const Eigen::Vector3d> points);

}  // namespace pcan::segmentation::detail

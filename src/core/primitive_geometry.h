#pragma once
// Point-to-primitive geometry: the signed distance from a point to a primitive's surface and the
// surface normal at the nearest surface point. Used to check normals against the simulator's
// truth, and by fitting and error colouring (issue 6). Unbounded primitives: a cylinder is
// infinite, a cone has one nappe (the side its axis points into).

#include <Eigen/Core>

#include "core/primitive.h"

namespace pcan::core {

// Unit normal of the surface nearest to p (outward for sphere, cylinder, cone and torus; the
// plane's n). Where it is undefined (p on a cylinder's axis, at a sphere's centre) any unit vector.
[[nodiscard]] Eigen::Vector3d primitiveNormalAt(const Primitive& primitive, const Eigen::Vector3d& p);

// Distance from p to the surface, positive outside (on the normal's side), negative inside.
[[nodiscard]] double primitiveSignedDistance(const Primitive& primitive, const Eigen::Vector3d& p);

}  // namespace pcan::core

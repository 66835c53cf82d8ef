#pragma once
// The analytic surfaces a simulated scene is built from, and ray intersection with each.
//
// Every surface is a bounded piece of one primitive of core/primitive.h (so that its truth can be
// stated as that primitive): a planar patch (union of rectangles minus rectangular holes, for walls
// with windows, L-shaped floors and box faces), a sphere, a finite open cylinder, a truncated open
// cone and a torus. Global frame, metres, double precision.

#include <Eigen/Core>
#include <optional>
#include <variant>
#include <vector>

#include "core/primitive.h"

namespace pcan::simulation {

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // unit length
};

// A rectangle [u0, u1] x [v0, v1] in a patch's (u, v) coordinates.
struct Rect {
  double u0, v0, u1, v1;
  [[nodiscard]] bool contains(double u, double v) const { return u >= u0 && u <= u1 && v >= v0 && v <= v1; }
};

struct PlanarPatch {
  Eigen::Vector3d origin;  // (u, v) = (0, 0)
  Eigen::Vector3d u, v;    // orthonormal in-plane axes; the normal is u x v
  std::vector<Rect> areas;
  std::vector<Rect> holes;  // windows, doors: rays pass through
};

struct SphereSurface {
  Eigen::Vector3d centre;
  double radius;
};

// Points base + s * axis + radius * (radial), 0 <= s <= length; no caps.
struct CylinderSurface {
  Eigen::Vector3d base;
  Eigen::Vector3d axis;  // unit
  double radius, length;
};

// Points at distance s along the axis from the apex, nearS <= s <= farS, radius s * tan(halfAngle).
struct ConeSurface {
  Eigen::Vector3d apex;
  Eigen::Vector3d axis;  // unit, from the apex into the opening
  double halfAngle, nearS, farS;
};

struct TorusSurface {
  Eigen::Vector3d centre;
  Eigen::Vector3d axis;  // unit
  double majorRadius, minorRadius;
};

using SurfaceShape = std::variant<PlanarPatch, SphereSurface, CylinderSurface, ConeSurface, TorusSurface>;

struct SurfaceHit {
  double distance;         // along the ray, > 0
  Eigen::Vector3d normal;  // unit, of the surface at the hit (either side)
};

// Nearest intersection with distance in (minDistance, maxDistance), if any.
[[nodiscard]] std::optional<SurfaceHit> intersect(const SurfaceShape& shape, const Ray& ray, double minDistance,
                                                  double maxDistance);

// The unbounded primitive the surface lies on (core/primitive.h conventions).
[[nodiscard]] core::Primitive primitiveOf(const SurfaceShape& shape);

// Axis-aligned bounds (min, max), for culling.
[[nodiscard]] std::pair<Eigen::Vector3d, Eigen::Vector3d> boundsOf(const SurfaceShape& shape);

}  // namespace pcan::simulation

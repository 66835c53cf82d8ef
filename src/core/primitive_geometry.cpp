#include "core/primitive_geometry.h"

#include <Eigen/Geometry>
#include <cmath>

namespace pcan::core {

namespace {

using Eigen::Vector3d;

Vector3d vec(const Primitive& p, int first) {
  return {p.parameters[first], p.parameters[first + 1], p.parameters[first + 2]};
}

// The component of v perpendicular to the unit axis a.
Vector3d radial(const Vector3d& v, const Vector3d& a) {
  return v - v.dot(a) * a;
}

Vector3d unitOr(const Vector3d& v, const Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-12 ? Vector3d(v / n) : fallback;
}

Vector3d anyPerpendicular(const Vector3d& a) {
  return a.cross(std::abs(a.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY()).normalized();
}

// A cone's nearest-point frame: for w = p - apex, split into along-axis s and radial distance q;
// the generator line through the apex at the half angle is at angle alpha from the axis.
struct ConeFrame {
  Vector3d axis, radialDir;
  double s, q, alpha;
};
ConeFrame coneFrame(const Primitive& c, const Vector3d& p) {
  const Vector3d apex = vec(c, 0), axis = vec(c, 3).normalized();
  const Vector3d w = p - apex;
  const Vector3d r = radial(w, axis);
  return {axis, unitOr(r, anyPerpendicular(axis)), w.dot(axis), r.norm(), c.parameters[6]};
}

}  // namespace

Eigen::Vector3d primitiveNormalAt(const Primitive& primitive, const Eigen::Vector3d& p) {
  switch (primitive.type) {
    case PrimitiveType::Plane:
      return vec(primitive, 0).normalized();
    case PrimitiveType::Sphere:
      return unitOr(p - vec(primitive, 0), Vector3d::UnitZ());
    case PrimitiveType::Cylinder: {
      const Vector3d axis = vec(primitive, 3).normalized();
      return unitOr(radial(p - vec(primitive, 0), axis), anyPerpendicular(axis));
    }
    case PrimitiveType::Cone: {
      const ConeFrame f = coneFrame(primitive, p);
      // Normal of the generator line: radial cos(alpha) minus axial sin(alpha).
      return (std::cos(f.alpha) * f.radialDir - std::sin(f.alpha) * f.axis).normalized();
    }
    case PrimitiveType::Torus: {
      const Vector3d centre = vec(primitive, 0), axis = vec(primitive, 3).normalized();
      const double major = primitive.parameters[7];
      const Vector3d w = p - centre;
      const Vector3d ringPoint = centre + major * unitOr(radial(w, axis), anyPerpendicular(axis));
      return unitOr(p - ringPoint, axis);
    }
  }
  return Vector3d::UnitZ();
}

double primitiveSignedDistance(const Primitive& primitive, const Eigen::Vector3d& p) {
  switch (primitive.type) {
    case PrimitiveType::Plane: {
      const Vector3d n = vec(primitive, 0);
      return (n.dot(p) + primitive.parameters[3]) / n.norm();
    }
    case PrimitiveType::Sphere:
      return (p - vec(primitive, 0)).norm() - primitive.parameters[3];
    case PrimitiveType::Cylinder:
      return radial(p - vec(primitive, 0), vec(primitive, 3).normalized()).norm() - primitive.parameters[6];
    case PrimitiveType::Cone: {
      const ConeFrame f = coneFrame(primitive, p);
      // Distance to the generator line in the (s, q) half-plane; behind the apex, to the apex.
      const double along = f.s * std::cos(f.alpha) + f.q * std::sin(f.alpha);
      const double across = f.q * std::cos(f.alpha) - f.s * std::sin(f.alpha);
      return along >= 0 ? across : std::copysign(std::hypot(f.s, f.q), across);
    }
    case PrimitiveType::Torus: {
      const Vector3d w = p - vec(primitive, 0);
      const Vector3d axis = vec(primitive, 3).normalized();
      return std::hypot(radial(w, axis).norm() - primitive.parameters[7], w.dot(axis)) - primitive.parameters[6];
    }
  }
  return 0;
}

}  // namespace pcan::core

#include "simulation/surfaces.h"

#include <Eigen/Geometry>
#include <cmath>

namespace pcan::simulation {

namespace {

using Eigen::Vector3d;

struct Interval {
  double minDistance, maxDistance;
  [[nodiscard]] bool contains(double t) const { return t > minDistance && t < maxDistance; }
};

// Real roots of a t^2 + b t + c, ascending; a may be (nearly) zero.
int solveQuadratic(double a, double b, double c, double roots[2]) {
  if (std::abs(a) < 1e-14) {
    if (std::abs(b) < 1e-14) return 0;
    roots[0] = -c / b;
    return 1;
  }
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return 0;
  // The numerically stable form: no cancellation between -b and the square root.
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  roots[0] = q / a;
  roots[1] = q != 0 ? c / q : roots[0];
  if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
  return 2;
}

// Any unit vector perpendicular to `a`.
Vector3d perpendicular(const Vector3d& a) {
  const Vector3d helper = std::abs(a.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  return a.cross(helper).normalized();
}

std::optional<SurfaceHit> hitPatch(const PlanarPatch& p, const Ray& ray, Interval range) {
  const Vector3d n = p.u.cross(p.v);
  const double denom = n.dot(ray.direction);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = n.dot(p.origin - ray.origin) / denom;
  if (!range.contains(t)) return std::nullopt;
  const Vector3d rel = ray.origin + t * ray.direction - p.origin;
  const double u = rel.dot(p.u), v = rel.dot(p.v);
  bool inside = false;
  for (const Rect& r : p.areas) inside = inside || r.contains(u, v);
  for (const Rect& r : p.holes) inside = inside && !r.contains(u, v);
  if (!inside) return std::nullopt;
  return SurfaceHit{t, n};
}

std::optional<SurfaceHit> hitSphere(const SphereSurface& s, const Ray& ray, Interval range) {
  const Vector3d w = ray.origin - s.centre;
  double roots[2];
  const int count = solveQuadratic(1.0, 2 * w.dot(ray.direction), w.squaredNorm() - s.radius * s.radius, roots);
  for (int i = 0; i < count; ++i) {
    if (range.contains(roots[i])) {
      return SurfaceHit{roots[i], (w + roots[i] * ray.direction) / s.radius};
    }
  }
  return std::nullopt;
}

std::optional<SurfaceHit> hitCylinder(const CylinderSurface& c, const Ray& ray, Interval range) {
  const Vector3d w = ray.origin - c.base;
  const Vector3d dPerp = ray.direction - ray.direction.dot(c.axis) * c.axis;
  const Vector3d wPerp = w - w.dot(c.axis) * c.axis;
  double roots[2];
  const int count =
      solveQuadratic(dPerp.squaredNorm(), 2 * dPerp.dot(wPerp), wPerp.squaredNorm() - c.radius * c.radius, roots);
  for (int i = 0; i < count; ++i) {
    const double t = roots[i];
    const double s = (w + t * ray.direction).dot(c.axis);
    if (range.contains(t) && s >= 0 && s <= c.length) {
      return SurfaceHit{t, (wPerp + t * dPerp).normalized()};
    }
  }
  return std::nullopt;
}

std::optional<SurfaceHit> hitCone(const ConeSurface& c, const Ray& ray, Interval range) {
  // (w.a)^2 = cos^2(alpha) |w|^2 with w = p - apex, on the nappe w.a >= 0.
  const double cos2 = std::pow(std::cos(c.halfAngle), 2);
  const Vector3d w = ray.origin - c.apex;
  const double da = ray.direction.dot(c.axis), wa = w.dot(c.axis);
  double roots[2];
  const int count = solveQuadratic(da * da - cos2, 2 * (da * wa - cos2 * ray.direction.dot(w)),
                                   wa * wa - cos2 * w.squaredNorm(), roots);
  for (int i = 0; i < count; ++i) {
    const double t = roots[i];
    const Vector3d p = w + t * ray.direction;
    const double s = p.dot(c.axis);
    if (range.contains(t) && s >= c.nearS && s <= c.farS) {
      return SurfaceHit{t, (s * c.axis - cos2 * p).normalized()};
    }
  }
  return std::nullopt;
}

// The quartic has no convenient closed form that stays accurate, so march the ray through the
// torus's bounding sphere in steps of a quarter of the tube radius and bisect the first sign change
// of the implicit function (a grazing ray that touches the tube within one step can be missed).
std::optional<SurfaceHit> hitTorus(const TorusSurface& tor, const Ray& ray, Interval range) {
  const Vector3d x = perpendicular(tor.axis), y = tor.axis.cross(x);
  auto toLocal = [&](const Vector3d& v) { return Vector3d(v.dot(x), v.dot(y), v.dot(tor.axis)); };
  const Vector3d o = toLocal(ray.origin - tor.centre), d = toLocal(ray.direction);
  const double big = tor.majorRadius, small = tor.minorRadius;
  auto f = [&](double t) {
    const Vector3d p = o + t * d;
    const double ring = std::hypot(p.x(), p.y()) - big;
    return ring * ring + p.z() * p.z() - small * small;  // < 0 inside the tube
  };
  double roots[2];
  const double bound = big + small;
  if (solveQuadratic(1.0, 2 * o.dot(d), o.squaredNorm() - bound * bound, roots) != 2) return std::nullopt;
  double t0 = std::max(roots[0], range.minDistance), t1 = std::min(roots[1], range.maxDistance);
  if (t0 >= t1) return std::nullopt;
  const double step = small / 4;
  double prevT = t0, prevF = f(t0);
  if (prevF <= 0) return std::nullopt;  // starting inside the tube: not a scanner position
  for (double t = t0 + step; prevT < t1; t += step) {
    t = std::min(t, t1);
    const double ft = f(t);
    if (ft <= 0) {
      double lo = prevT, hi = t;
      for (int i = 0; i < 50; ++i) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) > 0 ? lo : hi) = mid;
      }
      const double hitT = 0.5 * (lo + hi);
      const Vector3d p = o + hitT * d;
      const Vector3d ringPoint = big * Vector3d(p.x(), p.y(), 0).normalized();
      const Vector3d nLocal = (p - ringPoint).normalized();
      return SurfaceHit{hitT, nLocal.x() * x + nLocal.y() * y + nLocal.z() * tor.axis};
    }
    prevT = t;
    prevF = ft;
  }
  return std::nullopt;
}

}  // namespace

std::optional<SurfaceHit> intersect(const SurfaceShape& shape, const Ray& ray, double minDistance, double maxDistance) {
  const Interval range{minDistance, maxDistance};
  return std::visit(
      [&](const auto& s) -> std::optional<SurfaceHit> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, PlanarPatch>) return hitPatch(s, ray, range);
        if constexpr (std::is_same_v<T, SphereSurface>) return hitSphere(s, ray, range);
        if constexpr (std::is_same_v<T, CylinderSurface>) return hitCylinder(s, ray, range);
        if constexpr (std::is_same_v<T, ConeSurface>) return hitCone(s, ray, range);
        if constexpr (std::is_same_v<T, TorusSurface>) return hitTorus(s, ray, range);
      },
      shape);
}

core::Primitive primitiveOf(const SurfaceShape& shape) {
  core::Primitive p;
  auto put = [&p](std::initializer_list<double> values) {
    std::size_t i = 0;
    for (double v : values) p.parameters[i++] = v + 0.0;  // no "-0" in the truth files
  };
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, PlanarPatch>) {
          const Vector3d n = s.u.cross(s.v);
          p.type = core::PrimitiveType::Plane;
          put({n.x(), n.y(), n.z(), -n.dot(s.origin)});
        } else if constexpr (std::is_same_v<T, SphereSurface>) {
          p.type = core::PrimitiveType::Sphere;
          put({s.centre.x(), s.centre.y(), s.centre.z(), s.radius});
        } else if constexpr (std::is_same_v<T, CylinderSurface>) {
          p.type = core::PrimitiveType::Cylinder;
          put({s.base.x(), s.base.y(), s.base.z(), s.axis.x(), s.axis.y(), s.axis.z(), s.radius});
        } else if constexpr (std::is_same_v<T, ConeSurface>) {
          p.type = core::PrimitiveType::Cone;
          put({s.apex.x(), s.apex.y(), s.apex.z(), s.axis.x(), s.axis.y(), s.axis.z(), s.halfAngle});
        } else {
          p.type = core::PrimitiveType::Torus;
          put({s.centre.x(), s.centre.y(), s.centre.z(), s.axis.x(), s.axis.y(), s.axis.z(), s.minorRadius,
               s.majorRadius});
        }
      },
      shape);
  return p;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> boundsOf(const SurfaceShape& shape) {
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  auto add = [&](const Vector3d& p, double pad) {
    lo = lo.cwiseMin(p - Vector3d::Constant(pad));
    hi = hi.cwiseMax(p + Vector3d::Constant(pad));
  };
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, PlanarPatch>) {
          for (const Rect& r : s.areas) {
            for (double u : {r.u0, r.u1}) {
              for (double v : {r.v0, r.v1}) add(s.origin + u * s.u + v * s.v, 1e-9);
            }
          }
        } else if constexpr (std::is_same_v<T, SphereSurface>) {
          add(s.centre, s.radius);
        } else if constexpr (std::is_same_v<T, CylinderSurface>) {
          add(s.base, s.radius);
          add(s.base + s.length * s.axis, s.radius);
        } else if constexpr (std::is_same_v<T, ConeSurface>) {
          add(s.apex + s.nearS * s.axis, s.farS * std::tan(s.halfAngle));
          add(s.apex + s.farS * s.axis, s.farS * std::tan(s.halfAngle));
        } else {
          add(s.centre, s.majorRadius + s.minorRadius);
        }
      },
      shape);
  return {lo, hi};
}

}  // namespace pcan::simulation

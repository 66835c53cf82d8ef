#include "segmentation/efficient_ransac.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Random.h>
#include <CGAL/Shape_detection/Efficient_RANSAC.h>
#include <CGAL/property_map.h>

#include <Eigen/Core>
#include <cmath>

namespace pcan::segmentation::detail {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// With each point's index: detection reorders the input range, and its answers index the reordered one.
using PointWithNormal = std::tuple<Kernel::Point_3, Kernel::Vector_3, std::uint32_t>;
using Points = std::vector<PointWithNormal>;
using PointMap = CGAL::Nth_of_tuple_property_map<0, PointWithNormal>;
using NormalMap = CGAL::Nth_of_tuple_property_map<1, PointWithNormal>;
using Traits = CGAL::Shape_detection::Efficient_RANSAC_traits<Kernel, Points, PointMap, NormalMap>;
using Ransac = CGAL::Shape_detection::Efficient_RANSAC<Traits>;
using Plane = CGAL::Shape_detection::Plane<Traits>;
using Sphere = CGAL::Shape_detection::Sphere<Traits>;
using Cylinder = CGAL::Shape_detection::Cylinder<Traits>;
using Cone = CGAL::Shape_detection::Cone<Traits>;
using Torus = CGAL::Shape_detection::Torus<Traits>;

// The shape as packed primitive parameters (core/primitive.h); false for a degenerate one.
bool toPrimitive(const Ransac::Shape& shape, core::Primitive& out) {
  const auto unit = [](const Kernel::Vector_3& v, double* at) {
    const double n = std::sqrt(v.squared_length());
    if (!(n > 0)) return false;
    at[0] = v.x() / n, at[1] = v.y() / n, at[2] = v.z() / n;
    return true;
  };
  const auto point = [](const Kernel::Point_3& p, double* at) { at[0] = p.x(), at[1] = p.y(), at[2] = p.z(); };
  double* q = out.parameters.data();
  out.parameters = {};
  if (const auto* s = dynamic_cast<const Plane*>(&shape)) {
    const Kernel::Plane_3 p = *s;
    const double n = std::sqrt(p.a() * p.a() + p.b() * p.b() + p.c() * p.c());
    if (!(n > 0)) return false;
    out.type = core::PrimitiveType::Plane;
    out.parameters = {p.a() / n, p.b() / n, p.c() / n, p.d() / n};
    return true;
  }
  if (const auto* s = dynamic_cast<const Sphere*>(&shape)) {
    out.type = core::PrimitiveType::Sphere;
    point(s->center(), q);
    q[3] = s->radius();
    return true;
  }
  if (const auto* s = dynamic_cast<const Cylinder*>(&shape)) {
    out.type = core::PrimitiveType::Cylinder;
    point(s->axis().point(0), q);
    q[6] = s->radius();
    return unit(s->axis().to_vector(), q + 3);
  }
  if (const auto* s = dynamic_cast<const Cone*>(&shape)) {
    out.type = core::PrimitiveType::Cone;
    point(s->apex(), q);
    q[6] = s->angle();
    return unit(s->axis(), q + 3);
  }
  if (const auto* s = dynamic_cast<const Torus*>(&shape)) {
    out.type = core::PrimitiveType::Torus;
    point(s->center(), q);
    q[6] = s->minor_radius();
    q[7] = s->major_radius();
    return unit(s->axis(), q + 3);
  }
  return false;
}

}  // namespace

bool detectRansacShapes(std::span<const core::Vec3f> points, std::span<const core::Vec3f> normals,
                        std::span<const core::PrimitiveType> types, const RansacParameters& p,
                        const std::function<bool(double)>& keepGoing, std::vector<RansacShape>& shapes) {
  Points input(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    input[i] = {Kernel::Point_3(points[i].x, points[i].y, points[i].z),
                Kernel::Vector_3(normals[i].x, normals[i].y, normals[i].z), static_cast<std::uint32_t>(i)};
  }
  CGAL::get_default_random() = CGAL::Random(p.randomSeed);  // the same shapes on every run
  Ransac ransac;
  ransac.set_input(input);
  for (core::PrimitiveType t : types) {
    switch (t) {
      case core::PrimitiveType::Plane: ransac.add_shape_factory<Plane>(); break;
      case core::PrimitiveType::Sphere: ransac.add_shape_factory<Sphere>(); break;
      case core::PrimitiveType::Cylinder: ransac.add_shape_factory<Cylinder>(); break;
      case core::PrimitiveType::Cone: ransac.add_shape_factory<Cone>(); break;
      case core::PrimitiveType::Torus: ransac.add_shape_factory<Torus>(); break;
    }
  }
  Ransac::Parameters parameters;
  parameters.probability = p.probability;
  parameters.min_points = std::max<std::size_t>(3, p.minPoints);
  parameters.epsilon = p.epsilon;
  parameters.cluster_epsilon = p.clusterEpsilon;
  parameters.normal_threshold = p.normalThreshold;
  if (!ransac.detect(parameters, keepGoing)) return false;
  shapes.clear();
  for (const auto& shape : ransac.shapes()) {
    RansacShape out;
    if (!toPrimitive(*shape, out.primitive)) continue;
    for (std::size_t m : shape->indices_of_assigned_points()) out.members.push_back(std::get<2>(input[m]));
    shapes.push_back(std::move(out));
  }
  return true;
}

}  // namespace pcan::segmentation::detail

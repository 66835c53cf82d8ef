#include "segmentation/efficient_ransac.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Random.h>
#include <CGAL/Shape_detection/Efficient_RANSAC.h>
#include <CGAL/property_map.h>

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

}  // namespace

bool detectRansacPlanes(std::span<const core::Vec3f> points, std::span<const core::Vec3f> normals,
                        const RansacParameters& p, const std::function<bool(double)>& keepGoing,
                        std::vector<RansacPlane>& planes) {
  Points input(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    input[i] = {Kernel::Point_3(points[i].x, points[i].y, points[i].z),
                Kernel::Vector_3(normals[i].x, normals[i].y, normals[i].z), static_cast<std::uint32_t>(i)};
  }
  CGAL::get_default_random() = CGAL::Random(p.randomSeed);  // the same planes on every run
  Ransac ransac;
  ransac.set_input(input);
  ransac.add_shape_factory<Plane>();
  Ransac::Parameters parameters;
  parameters.probability = p.probability;
  parameters.min_points = std::max<std::size_t>(3, p.minPoints);
  parameters.epsilon = p.epsilon;
  parameters.cluster_epsilon = p.clusterEpsilon;
  parameters.normal_threshold = p.normalThreshold;
  if (!ransac.detect(parameters, keepGoing)) return false;
  planes.clear();
  for (const auto& shape : ransac.shapes()) {
    const auto* plane = dynamic_cast<const Plane*>(shape.get());
    if (!plane) continue;
    const Kernel::Plane_3 pl = *plane;
    Eigen::Vector3d n(pl.a(), pl.b(), pl.c());
    const double length = n.norm();
    if (!(length > 0)) continue;
    RansacPlane out;
    out.normal = n / length;
    out.offset = pl.d() / length;
    for (std::size_t m : shape->indices_of_assigned_points()) out.members.push_back(std::get<2>(input[m]));
    planes.push_back(std::move(out));
  }
  return true;
}

}  // namespace pcan::segmentation::detail

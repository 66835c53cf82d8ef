#include "segmentation/region_growing_planes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing_on_point_set.h>
#include <CGAL/property_map.h>

namespace pcan::segmentation::detail {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using PointWithNormal = std::pair<Kernel::Point_3, Kernel::Vector_3>;
using Points = std::vector<PointWithNormal>;
using PointMap = CGAL::First_of_pair_property_map<PointWithNormal>;
using NormalMap = CGAL::Second_of_pair_property_map<PointWithNormal>;
namespace RG = CGAL::Shape_detection::Point_set;
using NeighbourQuery = RG::K_neighbor_query<Kernel, Points, PointMap>;
using RegionType = RG::Least_squares_plane_fit_region<Kernel, Points, PointMap, NormalMap>;
using Sorting = RG::Least_squares_plane_fit_sorting<Kernel, Points, NeighbourQuery, PointMap>;
using RegionGrowing = CGAL::Shape_detection::Region_growing<Points, NeighbourQuery, RegionType, Sorting::Seed_map>;

}  // namespace

void growPlaneRegions(std::span<const core::Vec3f> points, std::span<const core::Vec3f> normals, double distance,
                      double angleDeg, std::size_t minPoints, std::size_t neighbours,
                      std::vector<std::vector<std::uint32_t>>& regions) {
  regions.clear();
  if (points.empty()) return;
  Points input(points.size());  // region growing keeps the input's order: indices are ours
  for (std::size_t i = 0; i < points.size(); ++i) {
    input[i] = {Kernel::Point_3(points[i].x, points[i].y, points[i].z),
                Kernel::Vector_3(normals[i].x, normals[i].y, normals[i].z)};
  }
  NeighbourQuery query(input, std::max<std::size_t>(3, neighbours));
  RegionType region(input, distance, angleDeg, std::max<std::size_t>(3, minPoints));
  Sorting sorting(input, query);
  sorting.sort();
  RegionGrowing growing(input, query, region, sorting.seed_map());
  std::vector<std::vector<std::size_t>> found;
  growing.detect(std::back_inserter(found));
  for (const auto& r : found) regions.emplace_back(r.begin(), r.end());
}

}  // namespace pcan::segmentation::detail

#pragma once
// One-click object in 3D (issue 4, tool 8): from a clicked point, grow over nearest neighbours
// while the surface stays smooth, so one click takes a wall, a table top or a chair's seat.
//
// Smooth-surface growth, as PCL's RegionGrowing and Rabbani et al. do it: a neighbour joins when
// its normal is within maxAngleDeg of the normal of the point it is reached from (sign ignored:
// normals of one surface may be flipped apart); only joined points whose curvature is at most
// maxCurvature grow further, so the growth crosses no crease but takes the crease's own points.
// Colour mode adds that a neighbour's colour must be within maxColourDistance (RGB units) of the
// point it is reached from. Needs normals and curvature (estimated on load).
//
// Neighbours are the k nearest and, for points of scans when the maps are given, the points of the
// 8 pixels around the point's pixel; either kind joins only within maxOffPlaneM of the tangent
// plane of the point it is reached from (the floor seen under a shelf's bottom board has the
// board's top 6 cm above among its k nearest). The k nearest alone are followed one way only: from
// a dense patch (where scans overlap, around the scanner's zenith, along one scan line at a grazing
// angle) none of them leads out to the sparser points beyond, so a click on a wall took a sliver of
// it (issue 12); the grid's links do. A click on a crease starts on one side only (object_selection.cpp).
// Then, outside colour mode, a region that is a plane continues across the shadows that cut it to
// the rest of that plane, and keeps only the points of that plane (plane_continuation.h).

#include <cstdint>
#include <span>
#include <vector>

#include "core/error.h"
#include "core/panoramic_map.h"
#include "core/point_cloud.h"
#include "selection/plane_continuation.h"
#include "spatial/neighbour_index.h"
#include "spatial/neighbour_graph.h"
#include "spatial/octree.h"

namespace pcan::selection {

struct SmoothGrowth {
  int neighbours = 16;
  double maxAngleDeg = 8;
  double maxCurvature = 0.07;
  double maxColourDistance = -1;  // < 0: colour not used
  double maxOffPlaneM = 0.01;     // a neighbour's largest distance from the point's tangent plane
  PlaneContinuation acrossGaps;   // the second phase, when the region is a plane (plane_continuation.h)
  // One per point, for a cloud whose file gave normals without it (the document's IndexCache
  // estimates it after load); empty: the cloud's own curvature.
  std::span<const float> curvature;
  // The cloud's octree, when there is one: the plane's continuation then reads only the points near
  // the plane instead of the whole cloud (the same answer; plane_continuation.h).
  const spatial::Octree* octree = nullptr;
};

// Sorted ids of the grown region, the seed included. The index (the k-d tree, or the octree: no
// copy of the positions, and the faster here, its knnAlong answering runs of nearby queries) must
// be built over `cloud`.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud,
                                                                          const spatial::NeighbourIndex& tree,
                                                                          std::uint32_t seed,
                                                                          const SmoothGrowth& options = {});
// The same over a neighbour graph kept for the cloud (its k replaces options.neighbours): each step
// follows stored edges instead of querying the tree, for a click per mouse move.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud,
                                                                          const spatial::NeighbourGraph& graph,
                                                                          std::uint32_t seed,
                                                                          const SmoothGrowth& options = {});
// The same with the scans' maps (core::Dataset::maps) whose grids the cloud's points came from
// (scanIndex, row, col); an empty span or a cloud without a scan grid: the k nearest only.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud,
                                                                          std::span<const core::PanoramicMap> maps,
                                                                          const spatial::NeighbourIndex& tree,
                                                                          std::uint32_t seed,
                                                                          const SmoothGrowth& options = {});
[[nodiscard]] core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud,
                                                                          std::span<const core::PanoramicMap> maps,
                                                                          const spatial::NeighbourGraph& graph,
                                                                          std::uint32_t seed,
                                                                          const SmoothGrowth& options = {});

}  // namespace pcan::selection

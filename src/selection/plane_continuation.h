#pragma once
// The second phase of a one-click smooth selection (object_selection.h, issue 12): a grown region
// that is a plane continues across the gaps in its sampling to the rest of that plane.
//
// A wall behind a shelf, a ring or a pipe is cut into patches by their shadows in every scan, and
// a growth along neighbours stops at each shadow's edge: a click took 17.5 % of a wall. So when the
// region fits a plane (robust residual sigma = 1.4826 x median |residual| within maxNoiseM, narrower
// spread at least minWidthM, so a 2 cm edge strip or a curved surface never counts), its band is
// 3 sigma (at least bandM) around the plane; the region keeps only its points in the band whose
// normals are within maxAngleDeg of the plane's (the other side of a crease, let in by blended
// normals, goes: a table top's 2 cm edges), and the other such points of the cloud that are
// reachable from it through gaps of at most maxGapM join it: candidates and region go into square
// cells of the plane, maxGapM / 6 wide (coarser over a building's floor), and a breadth-first walk
// from the region's cells steps to any candidate cell within maxGapM. The cells cover a window of
// the plane around the region, widened until what the walk reached, a step's reach around it, lies
// inside (a table top's plane crosses a whole building: only its own room's part is looked at). Separate coplanar surfaces further apart (two tables 1.4 m
// apart) stay apart; a parallel surface beyond the band (a shelf board 6 cm above the floor) or
// across the normal test (shelf boards against a wall) never joins.
//
// The candidates come from the octree when one is given (a query of the window's slab of the
// band: the leaves the plane passes through there), else from a pass over the whole cloud, which
// at 100 M points costs most of a click (issue 16). Both give the same points.

#include <cstdint>
#include <vector>

#include "core/point_cloud.h"
#include "spatial/octree.h"

namespace pcan::selection {

struct PlaneContinuation {
  double maxGapM = 0.35;     // <= 0: off
  double maxNoiseM = 0.01;   // the region's robust residual from its plane beyond this: no plane
  double minWidthM = 0.05;   // the region's narrower standard deviation in the plane below this: no plane
  double bandM = 0.003;      // the smallest half-width of the band around the plane
  double maxAngleDeg = 16;   // a candidate's normal against the plane's
};

// `region` sorted ids (a grown region); returns them with the points it continues to, sorted.
// `octree`, when given, must be built over `cloud`.
[[nodiscard]] std::vector<std::uint32_t> continueAcrossGaps(const core::PointCloud& cloud,
                                                            std::vector<std::uint32_t> region,
                                                            const PlaneContinuation& options = {},
                                                            const spatial::Octree* octree = nullptr);

}  // namespace pcan::selection

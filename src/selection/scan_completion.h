#pragma once
// Complete across scans (issue 4, tool 9): a selection made on one panorama covers an object only
// as that scanner saw it. This adds the points of the other scans that lie on the same surface:
// near a selected point of another scan (within maxDistanceM, or twice the points' spacing where
// that is larger, at most kMaxReachM), within maxDistanceM of its tangent plane, and similar to it
// (normal angle within maxAngleDeg, sign ignored; and, if maxColourDistance >= 0, colour within it). Added points are
// checked against the original selection only, so the completion never creeps along a surface
// beyond what the first scan selected. The thesis had users merge per-scan selections by hand.

#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"
#include "spatial/neighbour_index.h"

namespace pcan::selection {

inline constexpr double kMaxReachM = 0.1;

struct ScanCompletion {
  double maxDistanceM = 0.02;
  double maxAngleDeg = 15;
  double maxColourDistance = -1;  // < 0: colour not used
};

// `selected`: sorted ids. Returns them with the added points, sorted. Needs scan indices (points
// from panoramic maps) and normals; the tree must be built over `cloud`.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> completeAcrossScans(const core::PointCloud& cloud,
                                                                           const spatial::NeighbourIndex& tree,
                                                                           const std::vector<std::uint32_t>& selected,
                                                                           const ScanCompletion& options = {});

}  // namespace pcan::selection

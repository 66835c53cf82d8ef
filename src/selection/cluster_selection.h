#pragma once
// One-click object, cluster mode (issue 4, tool 8; object_selection.h is the smooth-surface mode):
// the dominant planes around the click (floor, walls: dominant_planes.h) are set aside, then the
// points within toleranceM of one another are grown from the clicked point, as LATTE and SAnE do
// for vehicles on a road. One click takes a whole chair, legs and back included, or a ball on the
// floor; objects that touch each other off those planes come together. A plane through the clicked
// point is kept: a click on a table top takes the table, legs included (and what stands on it).
//
// A point is set aside when it lies within planeSearch.distanceM of a dominant plane, anywhere in
// the cloud (the planes are unbounded, so the growth cannot leave the object along the floor).
// The plane the clicked point lies on (its normal along the plane's) is never set aside, unless
// one of the click's 8 nearest points stands on it (dominant_planes.h: where a cabinet meets the
// floor or a ring a table top, the object's lowest points lie within the noise of the plane with
// normals bent to it), or, where it bounds the space (a floor, a wall: kept, it floods the room),
// unless a point the growth's first step reaches stands on it (a click at a chair leg's foot,
// its 8 nearest all floor, the leg's next row 2.1 cm up). A large plane with points on both sides
// (a table top) is set aside, where points' normals agree with it, when the object stands on it:
// the click on the side it faces (the side most of its points' normals, oriented to their
// scanners, point to: a chair back's rear face is seen from behind) within supportHeightM, and off it by more than the plane distance or beside a point standing
// on it, the plane level, with nothing around the click going through it (an object's own face is
// no support); the points standing on it count only off the dominant planes (at a cabinet's foot,
// the floor in front of the cabinet's face does not stand on the face).
//
// Cost: every grown point asks for the points within toleranceM (maxGapM where sparse), so the
// gaps are bounded: toleranceM at most kMaxToleranceM, maxGapM at most kMaxGapM.
// Needs normals (estimated on load).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"
#include "selection/dominant_planes.h"
#include "spatial/neighbour_index.h"

namespace pcan::selection {

// Where a scan samples a surface sparsely (far away, at a grazing angle: scan lines far apart,
// points close along each) its points lie farther apart than toleranceM: a point with fewer than
// `sparseBelow` others within toleranceM joins those within maxGapM instead.
inline constexpr double kMaxToleranceM = 0.25;
inline constexpr double kMaxGapM = 0.5;

struct ClusterGrowth {
  double toleranceM = 0.05;  // the largest gap inside an object, (0, kMaxToleranceM]
  int sparseBelow = 8;
  double maxGapM = 0.25;             // [0, kMaxGapM]
  float supportHeightM = 0.3f;       // an object standing on a table top: its click at most this high
  double planeSearchRadiusM = 1.5;   // where dominant planes are looked for around the click
  PlaneSearch planeSearch;
};

struct ClusterSelection {
  std::vector<std::uint32_t> ids;  // sorted, the seed included
  std::vector<Eigen::Vector4d> removedPlanes;  // (n, d) in the global frame: n . x + d = 0
};

// The tree must be built over `cloud`.
[[nodiscard]] core::Result<ClusterSelection> selectCluster(const core::PointCloud& cloud, const spatial::NeighbourIndex& tree,
                                                           std::uint32_t seed, const ClusterGrowth& options = {});
}  // namespace pcan::selection

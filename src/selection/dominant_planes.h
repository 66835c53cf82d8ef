#pragma once
// The dominant planes around a point (internal to one-click cluster selection, cluster_selection.h):
// the floor, walls and other large flat surfaces near a click, found by RANSAC over the points
// within a radius, so that what rests on them or leans against them falls apart into objects.
//
// A hypothesis is one sampled point and its normal; it scores the sampled points within
// distanceM of its plane whose normals agree (within 20 degrees, sign ignored), and the best is
// refitted by least squares to those of its inliers that face the way most do (normals are
// oriented to their scanners: the two faces of a board seen from both sides are two planes). Planes are taken largest first, each from the points
// the earlier ones left, while one holds at least minShare of the neighbourhood. A plane counts
// as dominant only when it bounds the space: at most maxOtherSide of the neighbourhood lies on
// its far side. The floor, the walls and the ceiling do; a shelf's boards, a cabinet's top or a
// table top beside a chair have points above and below: they are reported apart, as `others`.
// Nor is the plane of the click reported (onThePlane: the click on the plane, its normal within
// 20 degrees of the plane's, and nothing standing on the plane beside it): the user chose that surface. The points of planes not reported are set aside
// all the same before the next search.
// looks at a few thousand points and takes a few milliseconds.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/point_cloud.h"

namespace pcan::selection {

struct LocalPlane {
  Eigen::Vector3f normal;  // unit, in the cloud's local frame
  float offset;            // normal . x + offset = 0 on the plane
  [[nodiscard]] float distance(const core::Vec3f& p) const {
    return normal.x() * p.x + normal.y() * p.y + normal.z() * p.z + offset;
  }
};

struct PlaneSearch {
  float distanceM = 0.02f;
  double maxOtherSide = 0.03;
  double minShare = 0.05;
  int maxPlanes = 4;
  std::size_t samples = 4000;    // points scored per hypothesis
  std::size_t hypotheses = 300;  // per plane
  std::uint32_t randomSeed = 1;
};

struct PlanesAround {
  std::vector<LocalPlane> bounding;  // the dominant planes, largest first
  std::vector<LocalPlane> others;    // planes with points on both sides (tables, shelves, boards)
};

// `neighbourhood`: ids of points of `cloud` (which has normals); `clicked`: the clicked point,
// then its nearest points; `reached`: the points the growth's first step reaches from the click
// (within its tolerance). A dominant plane through the click is not the clicked surface where one
// of those stands on it: the click lies at the foot of an object (a chair's leg scanned from the
// floor up at 2 cm a row has its lowest point on the floor, its 8 nearest all floor, the next
// point up the leg 2.1 cm away), and kept, the floor took the room.
[[nodiscard]] PlanesAround dominantPlanes(const core::PointCloud& cloud, std::span<const std::uint32_t> neighbourhood,
                                          std::span<const std::uint32_t> clicked,
                                          std::span<const std::uint32_t> reached, const PlaneSearch& options);

// Whether one of the points `around` stands on the plane: on the side it faces, more than a
// quarter of distanceM off it (above the noise), its normal more than 20 degrees from the plane's.
// Where an object meets a plane (a cabinet's foot on the floor, a ring's underside on a table top)
// the object's lowest points lie within the noise of the plane, their estimated normals bent to
// it: the click alone looks like the plane's, its neighbours rising from it do not.
[[nodiscard]] bool somethingStandsOn(const LocalPlane& plane, const core::PointCloud& cloud,
                                     std::span<const std::uint32_t> around, float distanceM);

// Whether the plane is the clicked surface: the click (clicked.front()) within distanceM of it,
// its normal within 20 degrees of the plane's, and nothing among `clicked` standing on it.
[[nodiscard]] bool onThePlane(const LocalPlane& plane, const core::PointCloud& cloud,
                              std::span<const std::uint32_t> clicked, float distanceM);

}  // namespace pcan::selection

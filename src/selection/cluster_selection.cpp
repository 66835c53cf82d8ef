#include "selection/cluster_selection.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <span>
#include <string>

#include "core/point_flags.h"
#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

core::Status checkInput(const core::PointCloud& cloud, std::size_t indexSize, std::uint32_t seed,
                        const ClusterGrowth& o) {
  const std::size_t n = cloud.pointCount();
  if (seed >= n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "cluster selection: point " + std::to_string(seed) +
                                                                 " does not exist (the cloud has " + std::to_string(n) +
                                                                 ")");
  }
  if (!cloud.hasNormals()) return core::makeError(core::ErrorCode::InvalidArgument, "cluster selection needs normals");
  if (indexSize != n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the neighbour index was built over another cloud");
  }
  if (!(o.toleranceM > 0) || !(o.planeSearchRadiusM >= 0) || !std::isfinite(o.planeSearchRadiusM)) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "cluster selection: the tolerance must be positive and the plane search radius finite");
  }
  // Each grown point looks at every point within the gap: beyond these, a click costs minutes.
  if (o.toleranceM > kMaxToleranceM || o.maxGapM > kMaxGapM) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "cluster selection: the gap is " + std::to_string(o.toleranceM) + " m and the sparse gap " +
                               std::to_string(o.maxGapM) + " m; at most " + std::to_string(kMaxToleranceM) +
                               " and " + std::to_string(kMaxGapM) + " m");
  }
  return {};
}

constexpr float kSupportAgreement = 0.94f;  // cos 20 degrees, as dominant_planes.h scores
constexpr int kMaxPlaneSearches = 4;         // beyond the first: an object 4 search radii across
constexpr std::size_t kClickNeighbours = 8;  // what the click is beside: onThePlane()

Eigen::Vector3f at(const core::PointCloud& cloud, std::uint32_t i) {
  const core::Vec3f& p = cloud.positions[i];
  return {p.x, p.y, p.z};
}

Eigen::Vector3f normalOf(const core::PointCloud& cloud, std::uint32_t i) {
  const core::Vec3f& n = cloud.normals[i];
  return {n.x, n.y, n.z};
}

// The planes, among those with points on both sides, that the clicked object stands on: the click
// lies on the side the plane faces (its normal faces the scanners that saw it), within
// supportHeightM, and either off the plane by more than the plane distance or beside points
// standing on it (dominant_planes.h: somethingStandsOn). A ring 2.5 cm thick lying on a table top
// shows its flank 0 to 2 cm above the top, normals bent to the top's at its foot, and a click
// there took the table when only clicks beyond 2 cm counted.
//
// A plane through the click (within the plane distance) is one the object stands on only where
// nothing around the click goes through it: fewer than kThroughPoints of the points within the
// tolerance lie more than half the plane distance behind it. An object's own face is such a plane
// too (RANSAC finds a chair's back, 44 x 50 cm, among the planes within 1.5 m), and a click at
// the face's edge has neighbours on the next face "standing on" it; set aside, it took a chair's
// back and left 40 % of the chair (room 7, chair 2). Behind a table top no scanner sees anything.
//
// What stands on such a plane is the object only off the bounding planes, which the growth sets
// aside: a click at a cabinet's foot lies on its front face (found with points on both sides: the
// cabinet behind, the room in front) and among its 8 nearest are floor points in front of the
// face, "standing on" it; set aside as the cabinet's support, the face left the click alone
// (36 / 42 / 46 of the cabinet's points within 1 cm of the floor, rooms 1 / 7 / 3, 500 x 1000).
//
// And a plane through the click is a support only where it is level (its normal within 20 degrees
// of the z axis, up in a scan's frame): objects stand on level surfaces, and a vertical plane
// through the click is the object's own face as well as a wall it touches (a wall that bounds the
// space is no support but a dominant plane). A column 40 cm across shows a vertical strip whose
// normals agree within 20 degrees, found as a plane with points on both sides; the click on it, a
// neighbour "standing on" it and nothing 1 cm behind within 5 cm (the column curves away 6 mm),
// it was set aside and left the click alone (room 1, click 533601, 500 x 1000). A ring hung 2 cm
// from a wall is clicked off the wall, beyond the plane distance.
constexpr std::size_t kThroughPoints = 3;

bool somethingGoesThrough(const LocalPlane& p, const core::PointCloud& cloud, std::span<const spatial::Neighbour> near,
                          float depth) {
  std::size_t behind = 0;
  for (const spatial::Neighbour& n : near) {
    behind += p.distance(cloud.positions[n.id]) < -depth;
    if (behind >= kThroughPoints) return true;
  }
  return false;
}

// Whether most of the plane's points among `around` (within distanceM, normals along its own)
// face the side its normal does: normals point to the scanners that saw them, so an object on
// that side stands where the scanners looked from. A chair back's rear face is seen from behind:
// clicked on the board's front face, 2.7 cm off it, it was set aside as the chair's support and
// the click took 31 % of the chair (room 3, chair 2, click 367234, 500 x 1000).
bool facesTheClick(const LocalPlane& p, const core::PointCloud& cloud, std::span<const std::uint32_t> around,
                   float distanceM) {
  std::size_t facing = 0, away = 0;
  for (std::uint32_t i : around) {
    if (std::abs(p.distance(cloud.positions[i])) > distanceM) continue;
    const float along = p.normal.dot(normalOf(cloud, i));
    facing += along >= kSupportAgreement;
    away += along <= -kSupportAgreement;
  }
  return facing > away;
}

std::vector<LocalPlane> supportingPlanes(const PlanesAround& found, const core::PointCloud& cloud,
                                         const spatial::NeighbourIndex& tree, std::span<const std::uint32_t> clicked,
                                         std::span<const std::uint32_t> around, const ClusterGrowth& o) {
  std::vector<LocalPlane> supports;
  const float distance = o.planeSearch.distanceM;
  std::vector<std::uint32_t> offBounding;  // of the click and its nearest, those the growth may take
  std::copy_if(clicked.begin(), clicked.end(), std::back_inserter(offBounding), [&](std::uint32_t i) {
    return std::none_of(found.bounding.begin(), found.bounding.end(),
                        [&](const LocalPlane& b) { return std::abs(b.distance(cloud.positions[i])) <= distance; });
  });
  std::vector<spatial::Neighbour> near;
  for (const LocalPlane& p : found.others) {
    const float height = p.distance(cloud.positions[clicked.front()]);
    if (height > o.supportHeightM || !facesTheClick(p, cloud, around, distance)) continue;
    if (height > distance) {
      supports.push_back(p);
      continue;
    }
    if (height <= -distance || std::abs(p.normal.z()) < kSupportAgreement ||
        !somethingStandsOn(p, cloud, offBounding, distance)) {
      continue;
    }
    if (near.empty()) tree.radius(at(cloud, clicked.front()), static_cast<float>(o.toleranceM), near, false);
    if (!somethingGoesThrough(p, cloud, near, 0.5f * distance)) supports.push_back(p);
  }
  return supports;
}

// The growth of cluster_selection.h; forEachNeighbour(u, visit) calls visit(v) for u's points
// within the tolerance.
template <typename ForEachNeighbour>
ClusterSelection grow(const core::PointCloud& cloud, const spatial::NeighbourIndex& tree, std::uint32_t seed,
                      const ClusterGrowth& o, const ForEachNeighbour& forEachNeighbour) {
  ClusterSelection result;
  // What the click is on is judged from its nearest points, itself included (dominant_planes.h).
  std::vector<std::uint32_t> clicked{seed};
  for (const spatial::Neighbour& n : tree.knn(at(cloud, seed), kClickNeighbours)) {
    if (n.id != seed) clicked.push_back(n.id);
  }
  std::vector<spatial::Neighbour> ball;
  const auto idsOf = [](const std::vector<spatial::Neighbour>& near) {
    std::vector<std::uint32_t> ids(near.size());
    std::transform(near.begin(), near.end(), ids.begin(), [](const spatial::Neighbour& n) { return n.id; });
    return ids;
  };
  std::vector<std::uint32_t> reached;  // the growth's first step: forEachNeighbour(seed)
  forEachNeighbour(seed, [&](std::uint32_t v) { reached.push_back(v); });
  std::vector<std::uint32_t> around;  // the points of the last plane search
  const auto planesAround = [&](std::uint32_t centre) {
    tree.radius(at(cloud, centre), static_cast<float>(o.planeSearchRadiusM), ball, false);
    around = idsOf(ball);
    return dominantPlanes(cloud, around, clicked, reached, o.planeSearch);
  };
  PlanesAround found = planesAround(seed);
  std::vector<LocalPlane> planes = found.bounding;
  const std::vector<LocalPlane> supports = supportingPlanes(found, cloud, tree, clicked, around, o);
  // Where the growth leaves the searched ball (a column up to the ceiling 2.8 m above its foot),
  // the planes there are searched too and the growth starts over: else it runs over a ceiling
  // it touches out of the first search's sight.
  std::vector<Eigen::Vector3f> centres{at(cloud, seed)};
  const auto searched = [&](std::uint32_t i) {
    const float r = static_cast<float>(o.planeSearchRadiusM);
    return std::any_of(centres.begin(), centres.end(), [&](const Eigen::Vector3f& c) {
      return (at(cloud, i) - c).squaredNorm() <= r * r;
    });
  };
  const auto onAPlane = [&](std::uint32_t i) {
    for (const LocalPlane& p : planes) {
      if (std::abs(p.distance(cloud.positions[i])) <= o.planeSearch.distanceM) return true;
    }
    // On a supporting plane: within half the distance whatever the normal (where the object meets
    // the plane, normals bend), else within the distance with the plane's normal.
    for (const LocalPlane& p : supports) {
      const float d = std::abs(p.distance(cloud.positions[i]));
      if (d <= 0.5f * o.planeSearch.distanceM ||
          (d <= o.planeSearch.distanceM && std::abs(p.normal.dot(normalOf(cloud, i))) >= kSupportAgreement)) {
        return true;
      }
    }
    return false;
  };
  // A click runs per mouse move, and a fresh array's pages cost more than the growth of a chair.
  core::ScopedPointFlags taken(cloud.pointCount());
  std::vector<std::uint32_t> frontier, onPlanes;
  for (int pass = 0;; ++pass) {
    frontier = {seed};
    result.ids = {seed};
    onPlanes.clear();
    taken->set(seed);
    std::optional<std::uint32_t> outside;
    while (!frontier.empty() && !outside) {
      const std::uint32_t u = frontier.back();
      frontier.pop_back();
      forEachNeighbour(u, [&](std::uint32_t v) {
        if (!taken->take(v)) return;  // decided once: on a plane or in the object
        if (onAPlane(v)) {
          onPlanes.push_back(v);
          return;
        }
        result.ids.push_back(v);
        frontier.push_back(v);
        if (!outside && pass < kMaxPlaneSearches && !searched(v)) outside = v;
      });
    }
    taken->reset(result.ids);
    taken->reset(onPlanes);
    if (!outside) break;
    centres.push_back(at(cloud, *outside));
    const PlanesAround more = planesAround(*outside);
    planes.insert(planes.end(), more.bounding.begin(), more.bounding.end());
  }
  sortIds(result.ids);
  std::vector<LocalPlane> setAside = planes;
  setAside.insert(setAside.end(), supports.begin(), supports.end());
  for (const LocalPlane& p : setAside) {
    // n . (x - origin) + offset = 0 in the global frame.
    const Eigen::Vector3d n = p.normal.cast<double>();
    result.removedPlanes.emplace_back(n.x(), n.y(), n.z(), static_cast<double>(p.offset) - n.dot(cloud.origin));
  }
  return result;
}

}  // namespace

core::Result<ClusterSelection> selectCluster(const core::PointCloud& cloud, const spatial::NeighbourIndex& tree,
                                             std::uint32_t seed, const ClusterGrowth& o) {
  if (auto s = checkInput(cloud, tree.pointCount(), seed, o); !s) return s.error();
  std::vector<spatial::Neighbour> near;
  const auto tolerance = static_cast<float>(o.toleranceM), maxGap = static_cast<float>(o.maxGapM);
  return grow(cloud, tree, seed, o, [&](std::uint32_t u, const auto& visit) {
    const Eigen::Vector3f p = at(cloud, u);
    tree.radius(p, tolerance, near, false);
    if (near.size() <= static_cast<std::size_t>(std::max(0, o.sparseBelow)) && maxGap > tolerance) {
      tree.radius(p, maxGap, near, false);  // itself included: fewer than sparseBelow others
    }
    for (const spatial::Neighbour& n : near) visit(n.id);
  });
}

}  // namespace pcan::selection

#include "selection/cluster_selection.h"

#include <algorithm>
#include <cmath>
#include <string>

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
  if (!(o.toleranceM > 0) || !std::isfinite(o.toleranceM) || !(o.planeSearchRadiusM >= 0) ||
      !std::isfinite(o.planeSearchRadiusM)) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "cluster selection: the tolerance must be positive and the plane search radius finite");
  }
  return {};
}

Eigen::Vector3f at(const core::PointCloud& cloud, std::uint32_t i) {
  const core::Vec3f& p = cloud.positions[i];
  return {p.x, p.y, p.z};
}

// The growth of cluster_selection.h; forEachNeighbour(u, visit) calls visit(v) for u's points
// within the tolerance.
template <typename ForEachNeighbour>
ClusterSelection grow(const core::PointCloud& cloud, const spatial::KdTree& tree, std::uint32_t seed,
                      const ClusterGrowth& o, const ForEachNeighbour& forEachNeighbour) {
  ClusterSelection result;
  std::vector<spatial::Neighbour> ball;
  tree.radius(at(cloud, seed), static_cast<float>(o.planeSearchRadiusM), ball, false);
  std::vector<std::uint32_t> around(ball.size());
  std::transform(ball.begin(), ball.end(), around.begin(), [](const spatial::Neighbour& n) { return n.id; });
  const std::vector<LocalPlane> planes = dominantPlanes(cloud, around, cloud.positions[seed], o.planeSearch);
  const auto onAPlane = [&](std::uint32_t i) {
    for (const LocalPlane& p : planes) {
      if (std::abs(p.distance(cloud.positions[i])) <= o.planeSearch.distanceM) return true;
    }
    return false;
  };
  // One flag a point, kept per thread and cleared after use: a click runs per mouse move, and a
  // fresh array's pages cost more than the growth of a chair.
  thread_local std::vector<std::uint8_t> takenOfThisThread;
  std::vector<std::uint8_t>& taken = takenOfThisThread;
  taken.resize(std::max(taken.size(), cloud.pointCount()), 0);
  std::vector<std::uint32_t> frontier{seed}, onPlanes;
  result.ids.push_back(seed);
  taken[seed] = 1;
  while (!frontier.empty()) {
    const std::uint32_t u = frontier.back();
    frontier.pop_back();
    forEachNeighbour(u, [&](std::uint32_t v) {
      if (taken[v]) return;
      taken[v] = 1;  // decided once: on a plane or in the object
      if (onAPlane(v)) {
        onPlanes.push_back(v);
        return;
      }
      result.ids.push_back(v);
      frontier.push_back(v);
    });
  }
  for (std::uint32_t i : result.ids) taken[i] = 0;
  for (std::uint32_t i : onPlanes) taken[i] = 0;
  sortIds(result.ids);
  for (const LocalPlane& p : planes) {
    // n . (x - origin) + offset = 0 in the global frame.
    const Eigen::Vector3d n = p.normal.cast<double>();
    result.removedPlanes.emplace_back(n.x(), n.y(), n.z(), static_cast<double>(p.offset) - n.dot(cloud.origin));
  }
  return result;
}

}  // namespace

core::Result<ClusterSelection> selectCluster(const core::PointCloud& cloud, const spatial::KdTree& tree,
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

#include "selection/object_selection.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

core::Status checkInput(const core::PointCloud& cloud, std::size_t indexSize, std::uint32_t seed) {
  const std::size_t n = cloud.pointCount();
  if (seed >= n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "object selection: point " + std::to_string(seed) +
                                                                 " does not exist (the cloud has " + std::to_string(n) +
                                                                 ")");
  }
  if (!cloud.hasNormals() || cloud.curvature.size() != n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "object selection needs normals and curvature");
  }
  if (indexSize != n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the neighbour index was built over another cloud");
  }
  return {};
}

Eigen::Vector3f at(const core::PointCloud& cloud, std::uint32_t i) {
  const core::Vec3f& p = cloud.positions[i];
  return {p.x, p.y, p.z};
}

// Calls visit(v) for the points of the 8 pixels around u's pixel in its scan (none for points
// without a scan grid) that lie within maxOffPlaneM of u's tangent plane: the grid links scan lines
// that k nearest neighbours leave apart (all of them on one line at grazing angles, all in one
// dense patch where scans overlap or at the zenith), and the plane test keeps it from stepping
// over a depth jump onto a parallel surface in front or behind.
template <typename Visit>
void forEachGridNeighbour(const core::PointCloud& cloud, std::span<const core::PanoramicMap> maps, std::uint32_t u,
                          double maxOffPlaneM, const Visit& visit) {
  if (maps.empty() || !cloud.hasScanGrid() || cloud.scanIndex[u] >= maps.size()) return;
  const core::PanoramicMap& m = maps[cloud.scanIndex[u]];
  const std::int64_t row = cloud.row[u], col = cloud.col[u];
  const Eigen::Vector3f p = at(cloud, u);
  const core::Vec3f& n = cloud.normals[u];
  for (std::int64_t r = row - 1; r <= row + 1; ++r) {
    for (std::int64_t c = col - 1; c <= col + 1; ++c) {
      if (r < 0 || c < 0 || r >= m.rows || c >= m.cols || (r == row && c == col)) continue;
      const std::int32_t v = m.pointIndex[static_cast<std::size_t>(r * m.cols + c)];
      if (v == core::kInvalidPoint) continue;
      const Eigen::Vector3f d = at(cloud, static_cast<std::uint32_t>(v)) - p;
      if (std::abs(n.x * d.x() + n.y * d.y() + n.z * d.z()) <= maxOffPlaneM) visit(static_cast<std::uint32_t>(v));
    }
  }
}

// The growth of object_selection.h; forEachNeighbour(u, visit) calls visit(v) for u's neighbours.
template <typename ForEachNeighbour>
std::vector<std::uint32_t> grow(const core::PointCloud& cloud, std::span<const core::PanoramicMap> maps,
                                std::uint32_t seed, const SmoothGrowth& o, const ForEachNeighbour& forEachNeighbour) {
  const bool byColour = o.maxColourDistance >= 0 && cloud.hasColours();
  const double minCos = std::cos(std::clamp(o.maxAngleDeg, 0.0, 90.0) * std::numbers::pi / 180.0);
  const double maxColourSquared = o.maxColourDistance * o.maxColourDistance;
  std::vector<std::uint8_t> taken(cloud.pointCount(), 0);
  std::vector<std::uint32_t> region{seed}, frontier{seed};
  taken[seed] = 1;
  // The growth starts from the smoothest of the clicked point's neighbours as well: the user chose
  // the surface, not that point's fit, which noise may have tilted or made rough.
  {
    std::uint32_t smoothest = seed;
    forEachNeighbour(seed, [&](std::uint32_t v) {
      if (cloud.curvature[v] < cloud.curvature[smoothest]) smoothest = v;
    });
    if (!taken[smoothest]) {
      taken[smoothest] = 1;
      region.push_back(smoothest);
      frontier.push_back(smoothest);
    }
  }
  while (!frontier.empty()) {
    const std::uint32_t u = frontier.back();
    frontier.pop_back();
    const core::Vec3f& nu = cloud.normals[u];
    const auto visit = [&](std::uint32_t v) {
      if (taken[v]) return;
      const core::Vec3f& nv = cloud.normals[v];
      if (std::abs(double{nu.x} * nv.x + double{nu.y} * nv.y + double{nu.z} * nv.z) < minCos) return;
      if (byColour) {
        const core::Rgb8 a = cloud.colours[u], b = cloud.colours[v];
        const double dr = a.r - b.r, dg = a.g - b.g, db = a.b - b.b;
        if (dr * dr + dg * dg + db * db > maxColourSquared) return;
      }
      taken[v] = 1;
      region.push_back(v);
      if (cloud.curvature[v] <= o.maxCurvature) frontier.push_back(v);
    };
    forEachNeighbour(u, visit);
    forEachGridNeighbour(cloud, maps, u, o.maxOffPlaneM, visit);
  }
  sortIds(region);
  return region;
}

}  // namespace

core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud, const spatial::KdTree& tree,
                                                            std::uint32_t seed, const SmoothGrowth& o) {
  return selectSmoothRegion(cloud, {}, tree, seed, o);
}

core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud,
                                                            const spatial::NeighbourGraph& graph, std::uint32_t seed,
                                                            const SmoothGrowth& o) {
  return selectSmoothRegion(cloud, {}, graph, seed, o);
}

core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud,
                                                            std::span<const core::PanoramicMap> maps,
                                                            const spatial::KdTree& tree, std::uint32_t seed,
                                                            const SmoothGrowth& o) {
  if (auto s = checkInput(cloud, tree.pointCount(), seed); !s) return s.error();
  const auto k = static_cast<std::size_t>(std::max(2, o.neighbours));
  std::vector<std::uint32_t> ids(k);
  std::vector<float> d(k);
  return grow(cloud, maps, seed, o, [&](std::uint32_t u, const auto& visit) {
    const core::Vec3f& p = cloud.positions[u];
    const std::size_t found = tree.knn({p.x, p.y, p.z}, k, ids.data(), d.data());
    for (std::size_t j = 0; j < found; ++j) visit(ids[j]);
  });
}

core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud,
                                                            std::span<const core::PanoramicMap> maps,
                                                            const spatial::NeighbourGraph& graph, std::uint32_t seed,
                                                            const SmoothGrowth& o) {
  if (auto s = checkInput(cloud, graph.pointCount(), seed); !s) return s.error();
  return grow(cloud, maps, seed, o, [&](std::uint32_t u, const auto& visit) {
    for (std::uint32_t v : graph.neighbours(u)) visit(v);
  });
}

}  // namespace pcan::selection

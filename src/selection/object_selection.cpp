#include "selection/object_selection.h"

#include <cmath>
#include <numbers>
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

// The growth of object_selection.h; forEachNeighbour(u, visit) calls visit(v) for u's neighbours.
template <typename ForEachNeighbour>
std::vector<std::uint32_t> grow(const core::PointCloud& cloud, std::uint32_t seed, const SmoothGrowth& o,
                                const ForEachNeighbour& forEachNeighbour) {
  const bool byColour = o.maxColourDistance >= 0 && cloud.hasColours();
  const double minCos = std::cos(std::clamp(o.maxAngleDeg, 0.0, 90.0) * std::numbers::pi / 180.0);
  const double maxColourSquared = o.maxColourDistance * o.maxColourDistance;
  std::vector<std::uint8_t> taken(cloud.pointCount(), 0);
  std::vector<std::uint32_t> region{seed}, frontier{seed};
  taken[seed] = 1;
  while (!frontier.empty()) {
    const std::uint32_t u = frontier.back();
    frontier.pop_back();
    const core::Vec3f& nu = cloud.normals[u];
    forEachNeighbour(u, [&](std::uint32_t v) {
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
    });
  }
  sortIds(region);
  return region;
}

}  // namespace

core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud, const spatial::KdTree& tree,
                                                            std::uint32_t seed, const SmoothGrowth& o) {
  if (auto s = checkInput(cloud, tree.pointCount(), seed); !s) return s.error();
  const auto k = static_cast<std::size_t>(std::max(2, o.neighbours));
  std::vector<std::uint32_t> ids(k);
  std::vector<float> d(k);
  return grow(cloud, seed, o, [&](std::uint32_t u, const auto& visit) {
    const core::Vec3f& p = cloud.positions[u];
    const std::size_t found = tree.knn({p.x, p.y, p.z}, k, ids.data(), d.data());
    for (std::size_t j = 0; j < found; ++j) visit(ids[j]);
  });
}

core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud,
                                                            const spatial::NeighbourGraph& graph, std::uint32_t seed,
                                                            const SmoothGrowth& o) {
  if (auto s = checkInput(cloud, graph.pointCount(), seed); !s) return s.error();
  return grow(cloud, seed, o, [&](std::uint32_t u, const auto& visit) {
    for (std::uint32_t v : graph.neighbours(u)) visit(v);
  });
}

}  // namespace pcan::selection

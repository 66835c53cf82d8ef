#include "selection/object_selection.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "core/point_flags.h"
#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

std::span<const float> curvatureOf(const core::PointCloud& cloud, const SmoothGrowth& o) {
  return o.curvature.empty() ? std::span<const float>(cloud.curvature.data(), cloud.curvature.size()) : o.curvature;
}

core::Status checkInput(const core::PointCloud& cloud, std::span<const float> curvature, std::size_t indexSize,
                        std::uint32_t seed) {
  const std::size_t n = cloud.pointCount();
  if (seed >= n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "object selection: point " + std::to_string(seed) +
                                                                 " does not exist (the cloud has " + std::to_string(n) +
                                                                 ")");
  }
  if (!cloud.hasNormals() || curvature.size() != n) {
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
// without a scan grid): the grid links scan lines that k nearest neighbours leave apart (all of
// them on one line at grazing angles, all in one dense patch where scans overlap or at the zenith).
template <typename Visit>
void forEachGridNeighbour(const core::PointCloud& cloud, std::span<const core::PanoramicMap> maps, std::uint32_t u,
                          const Visit& visit) {
  if (maps.empty() || !cloud.hasScanGrid() || cloud.scanIndex[u] >= maps.size()) return;
  const core::PanoramicMap& m = maps[cloud.scanIndex[u]];
  const std::int64_t row = cloud.row[u], col = cloud.col[u];
  if (row > 0 && col > 0 && row + 1 < m.rows && col + 1 < m.cols) {  // inside: no edge to test
    const std::int32_t* above = &m.pointIndex[static_cast<std::size_t>((row - 1) * m.cols + col - 1)];
    for (const std::int32_t* line : {above, above + m.cols, above + 2 * m.cols}) {
      for (int c = 0; c < 3; ++c) {
        if (line[c] != core::kInvalidPoint && (line != above + m.cols || c != 1))
          visit(static_cast<std::uint32_t>(line[c]));
      }
    }
    return;
  }
  for (std::int64_t r = row - 1; r <= row + 1; ++r) {
    for (std::int64_t c = col - 1; c <= col + 1; ++c) {
      if (r < 0 || c < 0 || r >= m.rows || c >= m.cols || (r == row && c == col)) continue;
      const std::int32_t v = m.pointIndex[static_cast<std::size_t>(r * m.cols + c)];
      if (v != core::kInvalidPoint) visit(static_cast<std::uint32_t>(v));
    }
  }
}

bool agree(const core::PointCloud& cloud, std::uint32_t a, std::uint32_t b, double minCos) {
  const core::Vec3f& na = cloud.normals[a];
  const core::Vec3f& nb = cloud.normals[b];
  return std::abs(double{na.x} * nb.x + double{na.y} * nb.y + double{na.z} * nb.z) >= minCos;
}

// Where the growth starts. From the smoothest of the clicked point's neighbours as well as the
// point: the user chose the surface, not that point's fit, which noise may have tilted or made
// rough. Where their normals disagree the click is on a crease, its fit between two surfaces (a
// floor point 8 mm from a wall's foot, its normal 78 degrees off the floor's), and the growth from
// both took both (issue 12: 22 % others): it starts from one surface's smoothest point only, that
// of the neighbours (the smoothest overall, or the smoothest of those whose normals disagree with
// it) whose tangent planes pass nearer the clicked point on average.
template <typename ForEachNeighbour>
std::vector<std::uint32_t> startsOf(const core::PointCloud& cloud, std::span<const float> curvature, std::uint32_t seed,
                                    double minCos, const ForEachNeighbour& forEachNeighbour) {
  std::vector<std::uint32_t> near;
  forEachNeighbour(seed, [&](std::uint32_t v) {
    if (v != seed) near.push_back(v);
  });
  const auto smoothestWhere = [&](const auto& keep) {
    std::uint32_t best = seed;
    for (std::uint32_t v : near) {
      if (keep(v) && (best == seed || curvature[v] < curvature[best])) best = v;
    }
    return best;
  };
  std::uint32_t smoothest = smoothestWhere([](std::uint32_t) { return true; });
  if (curvature[seed] <= curvature[smoothest]) smoothest = seed;
  if (smoothest == seed || agree(cloud, seed, smoothest, minCos)) return {seed, smoothest};
  const std::uint32_t other = smoothestWhere([&](std::uint32_t v) { return !agree(cloud, v, smoothest, minCos); });
  if (other == seed) return {smoothest};
  const Eigen::Vector3f p = at(cloud, seed);
  const auto meanOffPlane = [&](std::uint32_t anchor) {
    double sum = 0;
    int count = 0;
    for (std::uint32_t v : near) {
      if (!agree(cloud, v, anchor, minCos)) continue;
      const core::Vec3f& n = cloud.normals[v];
      const Eigen::Vector3f d = p - at(cloud, v);
      sum += std::abs(n.x * d.x() + n.y * d.y() + n.z * d.z());
      ++count;
    }
    return sum / count;  // the anchor itself agrees
  };
  return {meanOffPlane(smoothest) <= meanOffPlane(other) ? smoothest : other};
}

// The neighbours of a batch of points: the k nearest from the k-d tree or the octree, queried on
// every core (the queries are most of the growth's cost; the octree's knnAlong answers runs of them).
class TreeNeighbours {
 public:
  TreeNeighbours(const core::PointCloud& cloud, const spatial::NeighbourIndex& tree, std::size_t k)
      : m_cloud(cloud), m_tree(tree), m_k(k) {}
  template <typename Visit>
  void forOne(std::uint32_t u, const Visit& visit) const {
    std::vector<std::uint32_t> ids(m_k);
    std::vector<float> d(m_k);
    const std::size_t found = m_tree.knn(position(u), m_k, ids.data(), d.data());
    for (std::size_t j = 0; j < found; ++j) visit(ids[j]);
  }
  void fetch(std::span<const std::uint32_t> batch) {
    m_ids.resize(batch.size() * m_k);
    m_counts.resize(batch.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, batch.size(), kChunk), [&](const auto& range) {
      // The frontier comes a neighbourhood at a time, which the index's walk makes use of. The
      // thread's walk goes on from whichever chunk or batch it did last: with a new walk for each
      // chunk, its first query had no bound (2 % of the queries).
      spatial::NearbyWalk& walk = m_walks.local();
      std::array<Eigen::Vector3f, kChunk> queries;
      for (std::size_t first = range.begin(); first < range.end(); first += kChunk) {
        const std::size_t count = std::min(kChunk, range.end() - first);
        for (std::size_t j = 0; j < count; ++j) queries[j] = position(batch[first + j]);
        m_tree.knnAlong(std::span(queries).first(count), m_k, &m_ids[first * m_k], &m_counts[first], walk);
      }
    });
  }
  // Of the j-th point of the last batch fetched.
  template <typename Visit>
  void forFetched(std::size_t j, std::uint32_t, const Visit& visit) const {
    for (std::size_t c = 0; c < m_counts[j]; ++c) visit(m_ids[j * m_k + c]);
  }

 private:
  [[nodiscard]] Eigen::Vector3f position(std::uint32_t u) const { return at(m_cloud, u); }
  static constexpr std::size_t kChunk = 256;  // a chunk's queries lie along the frontier
  const core::PointCloud& m_cloud;
  const spatial::NeighbourIndex& m_tree;
  std::size_t m_k;
  std::vector<std::uint32_t> m_ids, m_counts;
  tbb::enumerable_thread_specific<spatial::NearbyWalk> m_walks;
};

// The neighbours kept in a graph: nothing to fetch.
class GraphNeighbours {
 public:
  explicit GraphNeighbours(const spatial::NeighbourGraph& graph) : m_graph(graph) {}
  template <typename Visit>
  void forOne(std::uint32_t u, const Visit& visit) const {
    for (std::uint32_t v : m_graph.neighbours(u)) visit(v);
  }
  void fetch(std::span<const std::uint32_t>) {}
  template <typename Visit>
  void forFetched(std::size_t, std::uint32_t u, const Visit& visit) const {
    forOne(u, visit);
  }

 private:
  const spatial::NeighbourGraph& m_graph;
};

// The growth of object_selection.h. Which points join does not depend on the order they are
// reached in (a point joins when some growing point reaching it passes the tests with it, and
// whether a point grows is its own curvature), so the frontier is taken in batches whose
// neighbours are fetched on every core.
template <typename Neighbours>
std::vector<std::uint32_t> grow(const core::PointCloud& cloud, std::span<const core::PanoramicMap> maps,
                                std::uint32_t seed, const SmoothGrowth& o, Neighbours& neighbours) {
  const bool byColour = o.maxColourDistance >= 0 && cloud.hasColours();
  const double minCos = std::cos(std::clamp(o.maxAngleDeg, 0.0, 90.0) * std::numbers::pi / 180.0);
  const double maxColourSquared = o.maxColourDistance * o.maxColourDistance;
  const std::span<const float> curvature = curvatureOf(cloud, o);
  std::vector<std::uint32_t> region;
  {  // the thread's flags are given back before the continuation asks for them
    core::ScopedPointFlags taken(cloud.pointCount());
    core::PointFlags& flags = *taken;
    std::vector<std::uint32_t> frontier, next;
    const auto forOne = [&](std::uint32_t u, const auto& visit) { neighbours.forOne(u, visit); };
    for (std::uint32_t start : startsOf(cloud, curvature, seed, minCos, forOne)) {
      if (!taken->take(start)) continue;
      region.push_back(start);
      frontier.push_back(start);
    }
    if (taken->take(seed)) region.push_back(seed);  // a click on a crease: the point itself is in
    constexpr std::size_t kBatch = 8192;            // the neighbours' buffer stays in cache
    while (!frontier.empty()) {
      next.clear();
      for (std::size_t first = 0; first < frontier.size(); first += kBatch) {
        const std::span<const std::uint32_t> batch =
            std::span<const std::uint32_t>(frontier).subspan(first, std::min(kBatch, frontier.size() - first));
        neighbours.fetch(batch);
        for (std::size_t j = 0; j < batch.size(); ++j) {
          const std::uint32_t u = batch[j];
          const core::Vec3f& nu = cloud.normals[u];
          const Eigen::Vector3f pu = at(cloud, u);
          const auto visit = [&](std::uint32_t v) {
            if (flags.test(v)) return;
            const core::Vec3f& nv = cloud.normals[v];
            if (std::abs(double{nu.x} * nv.x + double{nu.y} * nv.y + double{nu.z} * nv.z) < minCos) return;
            // Off u's tangent plane is a parallel surface in front or behind, not this one: across a
            // grid neighbour's depth jump, or among the k nearest of a sparsely seen floor under the
            // shelf's bottom board, whose top lies 6 cm above (issue 12: 2.3 % of a floor click).
            const Eigen::Vector3f d = at(cloud, v) - pu;
            if (std::abs(nu.x * d.x() + nu.y * d.y() + nu.z * d.z()) > o.maxOffPlaneM) return;
            if (byColour) {
              const core::Rgb8 a = cloud.colours[u], b = cloud.colours[v];
              const double dr = a.r - b.r, dg = a.g - b.g, db = a.b - b.b;
              if (dr * dr + dg * dg + db * db > maxColourSquared) return;
            }
            flags.set(v);
            region.push_back(v);
            if (curvature[v] <= o.maxCurvature) next.push_back(v);
          };
          neighbours.forFetched(j, u, visit);
          forEachGridNeighbour(cloud, maps, u, visit);
        }
      }
      frontier.swap(next);
    }
    taken->reset(region);
  }
  sortUniqueIds(region, cloud.pointCount());
  // Colour mode asks for a patch of one colour, which a plane's continuation would not keep to.
  if (byColour) return region;
  region = continueAcrossGaps(cloud, std::move(region), o.acrossGaps, o.octree);
  const auto place = std::lower_bound(region.begin(), region.end(), seed);
  if (place == region.end() || *place != seed) region.insert(place, seed);  // off its plane, but clicked
  return region;
}

}  // namespace

core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud, const spatial::NeighbourIndex& tree,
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
                                                            const spatial::NeighbourIndex& tree, std::uint32_t seed,
                                                            const SmoothGrowth& o) {
  if (auto s = checkInput(cloud, curvatureOf(cloud, o), tree.pointCount(), seed); !s) return s.error();
  TreeNeighbours neighbours(cloud, tree, static_cast<std::size_t>(std::max(2, o.neighbours)));
  return grow(cloud, maps, seed, o, neighbours);
}

core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud,
                                                            std::span<const core::PanoramicMap> maps,
                                                            const spatial::NeighbourGraph& graph, std::uint32_t seed,
                                                            const SmoothGrowth& o) {
  if (auto s = checkInput(cloud, curvatureOf(cloud, o), graph.pointCount(), seed); !s) return s.error();
  GraphNeighbours neighbours(graph);
  return grow(cloud, maps, seed, o, neighbours);
}

}  // namespace pcan::selection

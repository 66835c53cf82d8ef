// The Kruskal tree of region_hierarchy.h: the map's neighbour pairs counting-sorted by key in
// parallel, united in that order with a union-find, then laid out depth first.
#include "selection/region_hierarchy.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>

#include "selection/similarity_keys.h"
#include "spatial/range_jump.h"

namespace pcan::selection {

namespace {

constexpr std::uint32_t kNoPair = 0xffffffffu;
// Each pixel's pairs with its east, south-west, south and south-east neighbours: every 8-neighbour
// pair once. A pair's id is 4 * pixel + direction.
constexpr int kDirections = 4;

core::Error hierarchyError(std::string message) {
  return core::makeError(core::ErrorCode::InvalidArgument, "region growing: " + std::move(message));
}

// The key of a step between two pixels, kNoPair where they cannot join: across a range jump
// (spatial/range_jump.h: two surfaces, however alike), or in normal mode from an invalid pixel.
class PairKey {
 public:
  PairKey(const core::Dataset& d, const core::PanoramicMap& map, Similarity s) : m_map(map), m_similarity(s) {
    // Copies in pixel order: through pointIndex, a step along a row of a PTX scan (whose points
    // come column by column) would jump across the cloud.
    const bool normals = s == Similarity::Normal;
    const Eigen::Vector3f scanner = (map.viewpoint - d.cloud.origin).cast<float>();
    m_beams.resize(map.pixelCount());
    if (normals) m_normals.resize(map.pixelCount());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m_beams.size(), 1 << 14),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t p = r.begin(); p < r.end(); ++p) {
                          const std::int32_t i = map.pointIndex[p];
                          if (i < 0) continue;  // never read
                          const core::Vec3f& at = d.cloud.positions[static_cast<std::size_t>(i)];
                          m_beams[p] = spatial::beamSample({at.x - scanner.x(), at.y - scanner.y(), at.z - scanner.z()});
                          if (normals) m_normals[p] = d.cloud.normals[static_cast<std::size_t>(i)];
                        }
                      });
  }
  [[nodiscard]] std::uint32_t maxKey() const {
    return m_similarity == Similarity::Colour ? kMaxColourKey : AngleKeys::kMaxKey;
  }
  [[nodiscard]] std::uint32_t operator()(std::uint32_t u, std::uint32_t v) const {
    const bool valid = m_map.pointIndex[u] >= 0 && m_map.pointIndex[v] >= 0;
    if (valid && spatial::isRangeJump(m_beams[u], m_beams[v])) return kNoPair;
    if (m_similarity == Similarity::Colour) return colourKey(m_map.colours[u], m_map.colours[v]);
    if (!valid) return kNoPair;
    return m_angles.key(m_normals[u], m_normals[v]);
  }

 private:
  const core::PanoramicMap& m_map;
  Similarity m_similarity;
  core::Array<spatial::BeamSample> m_beams;  // seen from the scanner; valid pixels only
  core::Array<core::Vec3f> m_normals;  // normal mode, valid pixels only
  AngleKeys m_angles;
};

// All pairs sorted by key (ties in pixel order), and where each key's run starts.
struct SortedPairs {
  core::Array<std::uint32_t> ids;
  std::vector<std::uint32_t> keyStart;  // maxKey + 2 entries
};

SortedPairs sortPairs(const core::PanoramicMap& map, const PairKey& keyOf) {
  const std::uint32_t rows = map.rows, cols = map.cols;
  const std::size_t keys = std::size_t{keyOf.maxKey()} + 1;
  const std::size_t chunks = std::min<std::size_t>(rows, 2 * static_cast<std::size_t>(tbb::this_task_arena::max_concurrency()));
  const auto rowsOf = [&](std::size_t chunk) {
    return std::pair<std::uint32_t, std::uint32_t>(static_cast<std::uint32_t>(chunk * rows / chunks),
                                                   static_cast<std::uint32_t>((chunk + 1) * rows / chunks));
  };
  core::Array<std::uint32_t> pairKey(map.pixelCount() * kDirections);
  core::Array<std::uint32_t> count(chunks * keys);
  std::fill(count.begin(), count.end(), 0u);
  // Pass 1: every pair's key, and per chunk of rows how many of each key.
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t chunk) {
    std::uint32_t* histogram = count.data() + chunk * keys;
    const auto [begin, end] = rowsOf(chunk);
    for (std::uint32_t r = begin; r < end; ++r) {
      for (std::uint32_t c = 0; c < cols; ++c) {
        const std::uint32_t p = r * cols + c;
        const bool below = r + 1 < rows;
        const std::array<bool, kDirections> exists{c + 1 < cols, below && c > 0, below, below && c + 1 < cols};
        const std::array<std::uint32_t, kDirections> q{p + 1, p + cols - 1, p + cols, p + cols + 1};
        for (int d = 0; d < kDirections; ++d) {
          const std::uint32_t k = exists[d] ? keyOf(p, q[d]) : kNoPair;
          pairKey[std::size_t{p} * kDirections + d] = k;
          if (k != kNoPair) ++histogram[k];
        }
      }
    }
  });
  // Where each (key, chunk) writes: keys in order, chunks in order within a key.
  SortedPairs out;
  out.keyStart.resize(keys + 1);
  std::uint32_t total = 0;
  for (std::size_t k = 0; k < keys; ++k) {
    out.keyStart[k] = total;
    for (std::size_t chunk = 0; chunk < chunks; ++chunk) {
      const std::uint32_t n = count[chunk * keys + k];
      count[chunk * keys + k] = total;
      total += n;
    }
  }
  out.keyStart[keys] = total;
  out.ids.resize(total);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t chunk) {
    std::uint32_t* cursor = count.data() + chunk * keys;
    const auto [begin, end] = rowsOf(chunk);
    for (std::size_t id = std::size_t{begin} * cols * kDirections; id < std::size_t{end} * cols * kDirections; ++id) {
      const std::uint32_t k = pairKey[id];
      if (k != kNoPair) out.ids[cursor[k]++] = static_cast<std::uint32_t>(id);
    }
  });
  return out;
}

}  // namespace

core::Result<RegionHierarchy> RegionHierarchy::build(const core::Dataset& dataset, std::size_t mapIndex,
                                                     Similarity similarity, core::ProgressSink* progress) {
  if (mapIndex >= dataset.maps.size()) {
    return hierarchyError("no panoramic map " + std::to_string(mapIndex) + " (the dataset has " +
                          std::to_string(dataset.maps.size()) + ")");
  }
  const core::PanoramicMap& map = dataset.maps[mapIndex];
  if (similarity == Similarity::Normal && !dataset.cloud.hasNormals()) {
    return hierarchyError("normal-based growing needs normals");
  }
  const std::size_t n = map.pixelCount();
  if (n >= (std::size_t{1} << 30)) return hierarchyError("the map has too many pixels (at most 2^30)");
  RegionHierarchy h;
  h.m_similarity = similarity;
  h.m_map = &map;
  const auto pixels = static_cast<std::uint32_t>(n);
  h.m_order.resize(n);  // pixelCount() from here on

  core::reportProgress(progress, 0.0, "region hierarchy: sorting neighbour pairs");
  const SortedPairs pairs = sortPairs(map, PairKey(dataset, map, similarity));
  if (core::cancelRequested(progress)) return core::makeError(core::ErrorCode::Cancelled, "region hierarchy: cancelled");

  // Kruskal: unite the pairs in key order; each union that joins two components is a tree node.
  core::Array<std::uint32_t> root(n), rank(n), component(n);  // union-find; the tree node of each set
  for (std::uint32_t p = 0; p < pixels; ++p) root[p] = component[p] = p, rank[p] = 0;
  const auto find = [&](std::uint32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];  // path halving
    return x;
  };
  h.m_parent.resize(n == 0 ? 0 : 2 * n - 1);
  std::fill(h.m_parent.begin(), h.m_parent.end(), kNone);
  h.m_key.reserve(n);
  h.m_size.reserve(n);
  const std::array<std::uint32_t, kDirections> step{1, map.cols - 1, map.cols, map.cols + 1};
  const std::size_t keys = pairs.keyStart.size() - 1;
  for (std::size_t k = 0; k < keys; ++k) {
    for (std::uint32_t i = pairs.keyStart[k]; i < pairs.keyStart[k + 1]; ++i) {
      const std::uint32_t id = pairs.ids[i], p = id / kDirections;
      std::uint32_t a = find(p), b = find(p + step[id % kDirections]);
      if (a == b) continue;
      const auto node = static_cast<std::uint32_t>(n + h.m_key.size());
      h.m_parent[component[a]] = node;
      h.m_parent[component[b]] = node;
      h.m_key.push_back(static_cast<std::uint32_t>(k));
      h.m_size.push_back(h.size(component[a]) + h.size(component[b]));
      if (rank[a] < rank[b]) std::swap(a, b);
      root[b] = a;
      if (rank[a] == rank[b]) ++rank[a];
      component[a] = node;
    }
    if ((k & 1023) == 0 && keys > 0) {
      core::reportProgress(progress, 0.5 + 0.4 * static_cast<double>(pairs.keyStart[k]) / std::max(1u, pairs.keyStart[keys]),
                           "region hierarchy: uniting");
      if (core::cancelRequested(progress)) {
        return core::makeError(core::ErrorCode::Cancelled, "region hierarchy: cancelled");
      }
    }
  }
  const std::size_t unions = h.m_key.size(), nodes = n + unions;
  h.m_parent.resize(nodes);

  // Depth-first layout: the roots' runs one after another, then, parents before children (a
  // parent's index is higher), each child's run after its earlier siblings'.
  h.m_first.resize(nodes);
  std::uint32_t placed = 0;
  for (std::uint32_t x = 0; x < nodes; ++x) {
    if (h.m_parent[x] == kNone) h.m_first[x] = std::exchange(placed, placed + h.size(x));
  }
  core::Array<std::uint32_t> filled(unions);
  std::fill(filled.begin(), filled.end(), 0u);
  for (std::size_t x = nodes; x-- > 0;) {
    const std::uint32_t p = h.m_parent[x];
    if (p == kNone) continue;
    std::uint32_t& used = filled[p - n];
    h.m_first[x] = h.m_first[p] + used;
    used += h.size(static_cast<std::uint32_t>(x));
  }
  for (std::uint32_t p = 0; p < pixels; ++p) h.m_order[h.m_first[p]] = p;
  h.m_top.resize(unions);
  for (std::size_t u = unions; u-- > 0;) {
    const std::uint32_t p = h.m_parent[n + u];
    h.m_top[u] = p != kNone && h.m_key[p - n] == h.m_key[u] ? h.m_top[p - n] : static_cast<std::uint32_t>(n + u);
  }
  core::reportProgress(progress, 1.0, "region hierarchy: done");
  return h;
}

}  // namespace pcan::selection

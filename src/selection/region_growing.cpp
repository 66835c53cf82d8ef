// The priority flood of region_growing.h: a monotone bucket queue over integer keys (colour: the
// squared RGB distance; normal: the angle in hundredths of a degree), so no comparison heap.
#include "selection/region_growing.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "selection/pixel_selection.h"
#include "selection/similarity_keys.h"
#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

constexpr std::uint32_t kNever = std::numeric_limits<std::uint32_t>::max();

core::Error growError(std::string message) {
  return core::makeError(core::ErrorCode::InvalidArgument, "region growing: " + std::move(message));
}

// The key a step from pixel u to pixel v costs; kNever where v cannot be joined. Normal mode reads
// a copy of the normals in pixel order: through pointIndex, a step along a row of a PTX scan
// (whose points come column by column) would jump across the cloud.
class StepCost {
 public:
  StepCost(const core::Dataset& d, const core::PanoramicMap& map, Similarity s) : m_map(map), m_similarity(s) {
    if (s != Similarity::Normal) return;
    m_normals.resize(map.pixelCount());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m_normals.size(), 1 << 14),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t p = r.begin(); p < r.end(); ++p) {
                          const std::int32_t i = map.pointIndex[p];
                          m_normals[p] = i < 0 ? core::Vec3f{0, 0, 0} : d.cloud.normals[static_cast<std::size_t>(i)];
                        }
                      });
  }
  [[nodiscard]] std::uint32_t operator()(std::uint32_t u, std::uint32_t v) const {
    if (m_similarity == Similarity::Colour) return colourKey(m_map.colours[u], m_map.colours[v]);
    if (m_map.pointIndex[v] < 0) return kNever;  // u was joined, so it has a normal
    return m_angles.key(m_normals[u], m_normals[v]);
  }

 private:
  const core::PanoramicMap& m_map;
  Similarity m_similarity;
  core::Array<core::Vec3f> m_normals;  // per pixel (normal mode)
  AngleKeys m_angles;
};

// Dial's bucket queue for keys that only grow: one stack per key, each a list of cache-line chunks
// of 14 pixels, the chunks drawn from one pool and recycled through a free list. Pops read a
// chunk's pixels in a row (one cache miss per 14), and the pool stays as small as the frontier.
class BucketQueue {
 public:
  explicit BucketQueue(std::uint32_t maxKey) : m_head(maxKey + std::size_t{1}, kNone) {}
  [[nodiscard]] std::uint32_t keyCount() const { return static_cast<std::uint32_t>(m_head.size()); }
  void push(std::uint32_t key, std::uint32_t pixel) {
    std::uint32_t c = m_head[key];
    if (c == kNone || m_chunks[c].count == kChunkPixels) {
      const std::uint32_t fresh = allocate();
      m_chunks[fresh].next = c;
      m_head[key] = c = fresh;
    }
    Chunk& chunk = m_chunks[c];
    chunk.pixel[chunk.count++] = pixel;
  }
  bool pop(std::uint32_t key, std::uint32_t& pixel) {
    const std::uint32_t c = m_head[key];
    if (c == kNone) return false;
    Chunk& chunk = m_chunks[c];
    pixel = chunk.pixel[--chunk.count];
    if (chunk.count == 0) {
      m_head[key] = chunk.next;
      chunk.next = m_free;
      m_free = c;
    }
    return true;
  }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::uint32_t kChunkPixels = 14;
  struct alignas(64) Chunk {
    std::uint32_t next = kNone, count = 0;
    std::uint32_t pixel[kChunkPixels];
  };
  std::uint32_t allocate() {
    if (m_free != kNone) {
      const std::uint32_t c = m_free;
      m_free = m_chunks[c].next;
      m_chunks[c].count = 0;
      return c;
    }
    m_chunks.emplace_back();
    return static_cast<std::uint32_t>(m_chunks.size() - 1);
  }
  std::vector<std::uint32_t> m_head;
  std::vector<Chunk> m_chunks;
  std::uint32_t m_free = kNone;
};

}  // namespace

core::Result<RegionGrowth> RegionGrowth::grow(const core::Dataset& dataset, std::size_t mapIndex, std::uint32_t row,
                                              std::uint32_t col, Similarity similarity) {
  auto found = mapWithPixel(dataset, mapIndex, row, col);
  if (!found) return growError(found.error().message);
  const core::PanoramicMap& map = *found.value();
  const std::uint32_t seed = row * map.cols + col;
  if (similarity == Similarity::Normal) {
    if (!dataset.cloud.hasNormals()) return growError("normal-based growing needs normals");
    if (map.pointIndex[seed] < 0) return growError("the seed pixel is invalid (no point, so no normal)");
  }

  RegionGrowth g;
  g.m_similarity = similarity;
  g.m_map = &map;
  const std::uint32_t pixels = static_cast<std::uint32_t>(map.pixelCount());
  g.m_keyOfPixel.resize(pixels);
  std::fill(g.m_keyOfPixel.begin(), g.m_keyOfPixel.end(), kNever);
  BucketQueue queue(similarity == Similarity::Colour ? kMaxColourKey : AngleKeys::kMaxKey);
  const StepCost cost(dataset, map, similarity);
  g.m_order.reserve(pixels);
  g.m_keys.reserve(pixels);

  g.m_keyOfPixel[seed] = 0;
  queue.push(0, seed);
  const std::uint32_t rows = map.rows, cols = map.cols;
  // The 8 neighbours as index offsets, for pixels off the border; border pixels check each one.
  const std::int64_t stride = cols;
  const std::array<std::int64_t, 8> offsets{-stride - 1, -stride, -stride + 1, -1, 1, stride - 1, stride, stride + 1};
  const std::array<int, 8> rowStep{-1, -1, -1, 0, 0, 1, 1, 1}, colStep{-1, 0, 1, -1, 1, -1, 0, 1};
  // Pixels joining at the current key go on a plain stack instead of the bucket queue (the
  // "plain queue" of Barnes et al.'s priority-flood): within one key the order does not matter,
  // and the stack stays in cache while the queue's lists are scattered over its pool.
  std::vector<std::uint32_t> sameKey;
  for (std::uint32_t key = 0; key < queue.keyCount(); ++key) {
    std::uint32_t u;
    for (;;) {
      if (!sameKey.empty()) {
        u = sameKey.back();
        sameKey.pop_back();
      } else if (!queue.pop(key, u)) {
        break;
      }
      // A pixel's key only falls and it is queued once per key, so an entry whose key is not the
      // pixel's is stale (it was reached lower since), and no pixel is taken twice. Taken pixels
      // need no flag either: their key is at most the current one, so no step can lower it.
      if (g.m_keyOfPixel[u] != key) continue;
      g.m_order.push_back(u);
      g.m_keys.push_back(key);
      const std::uint32_t ur = u / cols, uc = u % cols;
      const bool inside = ur > 0 && uc > 0 && ur + 1 < rows && uc + 1 < cols;
      for (int n = 0; n < 8; ++n) {
        if (!inside) {
          const std::int64_t r = std::int64_t{ur} + rowStep[n], c = std::int64_t{uc} + colStep[n];
          if (r < 0 || c < 0 || r >= rows || c >= cols) continue;
        }
        const auto v = static_cast<std::uint32_t>(std::int64_t{u} + offsets[n]);
        if (g.m_keyOfPixel[v] <= key) continue;  // taken, or already reached as cheaply as possible
        const std::uint32_t step = cost(u, v);
        if (step == kNever) continue;
        const std::uint32_t k = std::max(key, step);
        if (k < g.m_keyOfPixel[v]) {
          g.m_keyOfPixel[v] = k;
          if (k == key) {
            sameKey.push_back(v);
          } else {
            queue.push(k, v);
          }
        }
      }
    }
  }
  return g;
}

double RegionGrowth::thresholdOfKey(std::uint32_t key) const {
  return m_similarity == Similarity::Colour ? std::sqrt(static_cast<double>(key)) : key * AngleKeys::kDegreesPerKey;
}

std::size_t RegionGrowth::prefixLength(double threshold) const {
  if (!(threshold >= 0)) return 1;  // the seed alone (also for NaN)
  // The largest key the threshold admits: key <= T^2 (colour), key <= T / 0.01 (normal).
  const double limit =
      m_similarity == Similarity::Colour ? threshold * threshold : threshold / AngleKeys::kDegreesPerKey + 1e-9;
  const auto last = std::upper_bound(m_keys.begin(), m_keys.end(), limit,
                                     [](double l, std::uint32_t k) { return l < static_cast<double>(k); });
  return std::max<std::size_t>(1, static_cast<std::size_t>(last - m_keys.begin()));
}

std::span<const std::uint32_t> RegionGrowth::pixelsInJoinOrder(double threshold) const {
  return {m_order.data(), prefixLength(threshold)};
}

PixelSelection RegionGrowth::at(double threshold) const {
  PixelSelection s;
  for (std::uint32_t pixel : pixelsInJoinOrder(threshold)) {
    const std::int32_t point = m_map->pointIndex[pixel];
    if (point >= 0) {
      s.points.push_back(static_cast<std::uint32_t>(point));
    } else {
      s.invalidPixels.push_back(pixel);
    }
  }
  sortIds(s.points);
  sortIds(s.invalidPixels);
  return s;
}

double RegionGrowth::joinThreshold(std::uint32_t pixel) const {
  if (pixel >= m_keyOfPixel.size() || m_keyOfPixel[pixel] == kNever) return std::numeric_limits<double>::infinity();
  return thresholdOfKey(m_keyOfPixel[pixel]);
}

double thresholdForDrag(double distanceFromSeed, double diagonal, double lowest, double highest) {
  if (!(diagonal > 0) || !(distanceFromSeed > 0)) return lowest;
  return lowest + (highest - lowest) * std::min(1.0, distanceFromSeed / diagonal);
}

}  // namespace pcan::selection

// The priority flood of region_growing.h: a monotone bucket queue over integer keys (colour: the
// squared RGB distance; normal: the angle in hundredths of a degree), so no comparison heap.
#include "selection/region_growing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "selection/similarity_keys.h"

namespace pcan::selection {

namespace {

constexpr std::uint32_t kNever = std::numeric_limits<std::uint32_t>::max();

core::Error growError(std::string message) {
  return core::makeError(core::ErrorCode::InvalidArgument, "region growing: " + std::move(message));
}

// The keys a step from pixel u to pixel v costs; kNever where v cannot be joined.
class StepCost {
 public:
  StepCost(const core::Dataset& d, const core::PanoramicMap& map, Similarity s)
      : m_cloud(d.cloud), m_map(map), m_similarity(s) {}
  [[nodiscard]] std::uint32_t operator()(std::uint32_t u, std::uint32_t v) const {
    if (m_similarity == Similarity::Colour) return colourKey(m_map.colours[u], m_map.colours[v]);
    const std::int32_t a = m_map.pointIndex[u], b = m_map.pointIndex[v];
    if (a < 0 || b < 0) return kNever;
    return m_angles.key(m_cloud.normals[static_cast<std::size_t>(a)], m_cloud.normals[static_cast<std::size_t>(b)]);
  }

 private:
  const core::PointCloud& m_cloud;
  const core::PanoramicMap& m_map;
  Similarity m_similarity;
  AngleKeys m_angles;
};

}  // namespace

core::Result<RegionGrowth> RegionGrowth::grow(const core::Dataset& dataset, std::size_t mapIndex, std::uint32_t row,
                                              std::uint32_t col, Similarity similarity) {
  if (mapIndex >= dataset.maps.size()) {
    return growError("scan " + std::to_string(mapIndex) + " does not exist (the dataset has " +
                     std::to_string(dataset.maps.size()) + " panoramic maps)");
  }
  const core::PanoramicMap& map = dataset.maps[mapIndex];
  if (row >= map.rows || col >= map.cols) {
    return growError("seed pixel (" + std::to_string(row) + ", " + std::to_string(col) + ") is outside the " +
                     std::to_string(map.rows) + " x " + std::to_string(map.cols) + " map");
  }
  const std::uint32_t seed = row * map.cols + col;
  if (similarity == Similarity::Normal) {
    if (!dataset.cloud.hasNormals()) return growError("normal-based growing needs normals");
    if (map.pointIndex[seed] < 0) return growError("the seed pixel is invalid (no point, so no normal)");
  }

  RegionGrowth g;
  g.m_similarity = similarity;
  g.m_map = &map;
  const std::uint32_t pixels = static_cast<std::uint32_t>(map.pixelCount());
  g.m_keyOfPixel.assign(pixels, kNever);
  std::vector<std::uint8_t> done(pixels, 0);
  std::vector<std::vector<std::uint32_t>> buckets(
      (similarity == Similarity::Colour ? kMaxColourKey : AngleKeys::kMaxKey) + std::size_t{1});
  const StepCost cost(dataset, map, similarity);

  g.m_keyOfPixel[seed] = 0;
  buckets[0].push_back(seed);
  const auto rows = static_cast<std::int64_t>(map.rows), cols = static_cast<std::int64_t>(map.cols);
  for (std::uint32_t key = 0; key < buckets.size(); ++key) {
    auto& bucket = buckets[key];
    while (!bucket.empty()) {
      const std::uint32_t u = bucket.back();
      bucket.pop_back();
      if (done[u]) continue;  // reached at a lower key since
      done[u] = 1;
      g.m_order.push_back(u);
      g.m_keys.push_back(key);
      const std::int64_t ur = u / cols, uc = u % cols;
      for (std::int64_t dr = -1; dr <= 1; ++dr) {
        for (std::int64_t dc = -1; dc <= 1; ++dc) {
          const std::int64_t r = ur + dr, c = uc + dc;
          if ((dr == 0 && dc == 0) || r < 0 || r >= rows || c < 0 || c >= cols) continue;
          const auto v = static_cast<std::uint32_t>(r * cols + c);
          if (done[v]) continue;
          const std::uint32_t step = cost(u, v);
          if (step == kNever) continue;
          const std::uint32_t k = std::max(key, step);
          if (k < g.m_keyOfPixel[v]) {
            g.m_keyOfPixel[v] = k;
            buckets[k].push_back(v);
          }
        }
      }
    }
    std::vector<std::uint32_t>().swap(bucket);  // free as we go
  }
  return g;
}

double RegionGrowth::thresholdOfKey(std::uint32_t key) const {
  return m_similarity == Similarity::Colour ? std::sqrt(static_cast<double>(key)) : key * AngleKeys::kDegreesPerKey;
}

std::size_t RegionGrowth::prefixLength(double threshold) const {
  if (!(threshold >= 0)) return 1;  // the seed alone (also for NaN)
  // The largest key the threshold admits: key <= T^2 (colour), key <= T / 0.01 (normal).
  const double limit = m_similarity == Similarity::Colour ? threshold * threshold
                                                          : threshold / AngleKeys::kDegreesPerKey + 1e-9;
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
  std::sort(s.points.begin(), s.points.end());
  std::sort(s.invalidPixels.begin(), s.invalidPixels.end());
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

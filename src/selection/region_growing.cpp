#include "selection/region_growing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "selection/pixel_selection.h"
#include "selection/similarity_keys.h"
#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

core::Error growError(std::string message) {
  return core::makeError(core::ErrorCode::InvalidArgument, "region growing: " + std::move(message));
}

}  // namespace

core::Result<RegionGrowth> RegionGrowth::grow(std::shared_ptr<const RegionHierarchy> hierarchy, std::uint32_t row,
                                              std::uint32_t col) {
  const core::PanoramicMap& map = hierarchy->map();
  if (row >= map.rows || col >= map.cols) {
    return growError("pixel (" + std::to_string(row) + ", " + std::to_string(col) + ") is outside the " +
                     std::to_string(map.rows) + " x " + std::to_string(map.cols) + " map");
  }
  RegionGrowth g;
  g.m_seed = row * map.cols + col;
  if (hierarchy->similarity() == Similarity::Normal && map.pointIndex[g.m_seed] < 0) {
    return growError("the seed pixel is invalid (no point, so no normal)");
  }
  for (std::uint32_t node = hierarchy->parent(g.m_seed); node != RegionHierarchy::kNone;
       node = hierarchy->parent(node)) {
    node = hierarchy->sameKeyTop(node);
    g.m_chain.push_back(node);
    g.m_chainKeys.push_back(hierarchy->key(node));
  }
  g.m_hierarchy = std::move(hierarchy);
  return g;
}

core::Result<RegionGrowth> RegionGrowth::grow(const core::Dataset& dataset, std::size_t mapIndex, std::uint32_t row,
                                              std::uint32_t col, Similarity similarity) {
  auto found = mapWithPixel(dataset, mapIndex, row, col);
  if (!found) return growError(found.error().message);
  if (similarity == Similarity::Normal && found.value()->pointIndex[row * found.value()->cols + col] < 0) {
    return growError("the seed pixel is invalid (no point, so no normal)");  // before building anything
  }
  auto hierarchy = RegionHierarchy::build(dataset, mapIndex, similarity);
  if (!hierarchy) return hierarchy.error();
  return grow(std::make_shared<const RegionHierarchy>(std::move(hierarchy).value()), row, col);
}

double RegionGrowth::thresholdOfKey(std::uint32_t key) const {
  return similarity() == Similarity::Colour ? std::sqrt(static_cast<double>(key)) : key * AngleKeys::kDegreesPerKey;
}

std::span<const std::uint32_t> RegionGrowth::pixels(double threshold) const {
  const RegionHierarchy& h = *m_hierarchy;
  std::uint32_t node = m_seed;  // the seed alone, also for a negative or NaN threshold
  if (threshold >= 0) {
    // The largest key the threshold admits: key <= T^2 (colour), key <= T / 0.01 (normal).
    const double limit =
        similarity() == Similarity::Colour ? threshold * threshold : threshold / AngleKeys::kDegreesPerKey + 1e-9;
    const auto last = std::upper_bound(m_chainKeys.begin(), m_chainKeys.end(), limit,
                                       [](double l, std::uint32_t k) { return l < static_cast<double>(k); });
    if (last != m_chainKeys.begin()) node = m_chain[static_cast<std::size_t>(last - m_chainKeys.begin()) - 1];
  }
  return h.pixelOrder().subspan(h.first(node), h.size(node));
}

PixelSelection RegionGrowth::at(double threshold) const {
  PixelSelection s;
  const core::PanoramicMap& map = m_hierarchy->map();
  for (std::uint32_t pixel : pixels(threshold)) {
    const std::int32_t point = map.pointIndex[pixel];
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
  const RegionHierarchy& h = *m_hierarchy;
  if (pixel >= h.pixelCount()) return std::numeric_limits<double>::infinity();
  if (pixel == m_seed) return 0;
  // The first ancestor whose run holds the pixel: the runs grow along the chain.
  const std::uint32_t at = h.first(pixel);
  const auto holds = [&](std::uint32_t node) { return at >= h.first(node) && at < h.first(node) + h.size(node); };
  const auto it = std::partition_point(m_chain.begin(), m_chain.end(), [&](std::uint32_t node) { return !holds(node); });
  if (it == m_chain.end()) return std::numeric_limits<double>::infinity();
  return thresholdOfKey(h.key(*it));
}

double thresholdForDrag(double distanceFromSeed, double diagonal, double lowest, double highest) {
  if (!(diagonal > 0) || !(distanceFromSeed > 0)) return lowest;
  return lowest + (highest - lowest) * std::min(1.0, distanceFromSeed / diagonal);
}

}  // namespace pcan::selection

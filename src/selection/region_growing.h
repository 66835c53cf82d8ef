#pragma once
// Region growing on a panoramic map (thesis 3.4.1, listing 3.2; issue 4, tool 7).
//
// The thesis grows from a seed pixel over the 8 neighbours, a neighbour joining when it is similar
// enough to the pixel it grows from: colour distance (Euclidean in RGB, 0..441.7) or the angle
// between the two pixels' normals (degrees) at most the threshold. It re-grew the region on every
// mouse move. Here one pass (a priority flood, Dijkstra with max instead of +) gives every pixel
// the smallest threshold at which that growing reaches it: the minimax cost of a path from the
// seed. The region at any threshold is then the pixels of cost <= threshold, and since the pass
// records pixels in order of cost, it is a prefix of that order: a drag costs a binary search and
// a copy.
//
// Exactness: colour costs are kept as integer squared distances, so the region equals the
// thesis's growing at every threshold. Angles are kept in steps of 0.01 degree, rounded up: the
// region at T lies between the exact one at T - 0.01 and at T.
// Invalid pixels (no point) join by colour like any other (their colour is the file's, often
// black); in normal mode they have no normal and never join. A seed on an invalid pixel in
// normal mode, or outside the map, is an error. Neighbours do not wrap around the azimuth seam
// (the first and last columns), as in the thesis. The dataset must outlive the RegionGrowth.

#include <cstdint>
#include <span>
#include <vector>

#include "core/array.h"
#include "core/dataset.h"
#include "core/error.h"

namespace pcan::selection {

enum class Similarity { Colour, Normal };

// A selection on a panoramic map: the points of its valid pixels, and its invalid pixels
// (row-major pixel indices of the map), each sorted ascending.
struct PixelSelection {
  std::vector<std::uint32_t> points;
  std::vector<std::uint32_t> invalidPixels;
};

class RegionGrowth {
 public:
  // Runs the pass over map `mapIndex` of `dataset` from pixel (row, col); row-major pixel
  // row * cols + col (for PTX: row = the index within a column). Normal mode needs cloud normals.
  [[nodiscard]] static core::Result<RegionGrowth> grow(const core::Dataset& dataset, std::size_t mapIndex,
                                                       std::uint32_t row, std::uint32_t col, Similarity similarity);

  [[nodiscard]] Similarity similarity() const { return m_similarity; }
  // The region at `threshold` (RGB units or degrees); the seed is always in it.
  [[nodiscard]] PixelSelection at(double threshold) const;
  // Its pixels (row-major indices) in the order they join: the region at any threshold is a prefix.
  [[nodiscard]] std::span<const std::uint32_t> pixelsInJoinOrder(double threshold) const;
  // The smallest threshold at which `pixel` joins; +infinity if it never does.
  [[nodiscard]] double joinThreshold(std::uint32_t pixel) const;

 private:
  RegionGrowth() = default;
  [[nodiscard]] std::size_t prefixLength(double threshold) const;
  [[nodiscard]] double thresholdOfKey(std::uint32_t key) const;

  Similarity m_similarity = Similarity::Colour;
  const core::PanoramicMap* m_map = nullptr;
  // Huge-page arrays (core::Array): on these machines first touching 4 KiB pages costs more than
  // the flood itself.
  core::Array<std::uint32_t> m_order;       // pixels reached, by nondecreasing key
  core::Array<std::uint32_t> m_keys;        // their keys, same order
  core::Array<std::uint32_t> m_keyOfPixel;  // per pixel; kNever when not reached
};

// The thesis's drag mapping (5.6.2): the mouse's distance from the seed, over the map's diagonal
// (both in the same units), mapped linearly onto [lowest, highest] and clamped there. Defaults:
// colour [0, 255 sqrt 3], normal [0, 90] degrees.
[[nodiscard]] double thresholdForDrag(double distanceFromSeed, double diagonal, double lowest, double highest);

}  // namespace pcan::selection

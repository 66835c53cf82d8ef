#pragma once
// Region growing on a panoramic map (thesis 3.4.1, listing 3.2; issue 4, tool 7).
//
// The thesis grows from a seed pixel over the 8 neighbours, a neighbour joining when it is similar
// enough to the pixel it grows from: colour distance (Euclidean in RGB, 0..441.7) or the angle
// between the two pixels' normals (degrees) at most the threshold. It re-grew the region on every
// mouse move. Here the map's RegionHierarchy (region_hierarchy.h) holds the regions of every seed
// at every threshold; a growth is the seed's chain of ancestors in it, so the region at any
// threshold is a binary search and one run of pixels, and each pixel's join threshold (the
// minimax cost of a path from the seed) is known.
//
// Unlike the thesis, a step never crosses a range jump between two valid pixels (two surfaces:
// region_hierarchy.h), in either mode. Otherwise colour regions equal the thesis's growing at
// every threshold. Angles are kept in steps of 0.01 degree, rounded up: the region at T lies
// between the exact one at T - 0.01 and at T. Invalid pixels (no point) join by colour like any
// other (their colour is the file's, often black); in normal mode they have no normal and never
// join. A seed on an invalid pixel in normal mode, or outside the map, is an error.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "selection/region_hierarchy.h"

namespace pcan::selection {

// A selection on a panoramic map: the points of its valid pixels, and its invalid pixels
// (row-major pixel indices of the map), each sorted ascending.
struct PixelSelection {
  std::vector<std::uint32_t> points;
  std::vector<std::uint32_t> invalidPixels;
};

class RegionGrowth {
 public:
  // From pixel (row, col) of the hierarchy's map (row-major pixel row * cols + col; for PTX: row =
  // the index within a column). The GUI keeps a hierarchy per map and mode: this then takes
  // microseconds.
  [[nodiscard]] static core::Result<RegionGrowth> grow(std::shared_ptr<const RegionHierarchy> hierarchy,
                                                       std::uint32_t row, std::uint32_t col);
  // One shot, as the command line does: builds the hierarchy of map `mapIndex` first. The dataset
  // must outlive the growth.
  [[nodiscard]] static core::Result<RegionGrowth> grow(const core::Dataset& dataset, std::size_t mapIndex,
                                                       std::uint32_t row, std::uint32_t col, Similarity similarity);

  [[nodiscard]] Similarity similarity() const { return m_hierarchy->similarity(); }
  // The region at `threshold` (RGB units or degrees); the seed is always in it.
  [[nodiscard]] PixelSelection at(double threshold) const;
  // Its pixels (row-major indices), as one run of the hierarchy's pixelOrder(). The run at a higher
  // threshold holds the run at a lower one, so a drag updates a mask by the pieces between them.
  [[nodiscard]] std::span<const std::uint32_t> pixels(double threshold) const;
  // The smallest threshold at which `pixel` joins; +infinity if it never does.
  [[nodiscard]] double joinThreshold(std::uint32_t pixel) const;

 private:
  RegionGrowth() = default;
  [[nodiscard]] double thresholdOfKey(std::uint32_t key) const;

  std::shared_ptr<const RegionHierarchy> m_hierarchy;
  std::uint32_t m_seed = 0;
  // The seed's ancestors where the key rises (each the highest of its key), and their keys.
  std::vector<std::uint32_t> m_chain, m_chainKeys;
};

// The thesis's drag mapping (5.6.2): the mouse's distance from the seed, over the map's diagonal
// (both in the same units), mapped linearly onto [lowest, highest] and clamped there. Defaults:
// colour [0, 255 sqrt 3], normal [0, 90] degrees.
[[nodiscard]] double thresholdForDrag(double distanceFromSeed, double diagonal, double lowest, double highest);

}  // namespace pcan::selection

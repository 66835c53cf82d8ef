#pragma once
// The order the 3D view draws points in, and what a frame draws of it (issue 14's level of
// detail: "a stride over each visible node's run, nearer nodes denser").
//
// Pages: the octree's runs (spatial/octree.h: a node's points are one run of its Morton order)
// cut into pages of at most kPagePoints, each a box in space: nodes small enough are taken whole,
// and neighbouring small ones are merged. A page's points are ranked so that any first k ranks
// are an even k/n of the page: rank r is run entry r * step mod n, step about n times the golden
// ratio's fraction (coprime to n), so the first k entries fall at near-equal gaps along the run
// (the three-gap theorem), and a run in Morton order walks the whole cell.
//
// Levels: the buffers hold every page's first n/64 ranks first, page after page, then every
// page's ranks up to n/16, then up to n/4, then the rest. So the first slots uploaded are a thin
// version of the whole cloud (a scan appears whole while it goes up), and a page's first k ranks
// are at most kLevels ranges of slots. Point -> slot is a table; slot -> point is computed.
//
// A frame: the pages a camera sees (a page wholly outside the view, or above the ceiling cut,
// is not drawn at all) share the point budget in proportion to the area they cover on screen, a
// page getting at most all of its points; so nearer pages are drawn denser and the points on
// screen are about evenly dense. A still camera then completes the visible pages, nearest first.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/array.h"
#include "spatial/octree.h"

namespace pcan::gui {

class DrawOrder {
 public:
  static constexpr std::uint32_t kPagePoints = 1u << 15;
  static constexpr int kLevels = 4;
  // The ranks of a page of n points that levels 0 to `level` hold: the first n/64, n/16, n/4, n
  // (rounded up).
  [[nodiscard]] static std::uint32_t levelEnd(std::uint32_t n, int level) {
    if (level < 0) return 0;
    if (level >= kLevels - 1) return n;
    const int shift = 6 - 2 * level;
    return static_cast<std::uint32_t>((std::uint64_t{n} + (1u << shift) - 1) >> shift);
  }

  struct Page {
    spatial::Aabb bounds;    // of its points, local coordinates
    float extent;            // the sum of its octree nodes' squared box diagonals, m^2: its size on
                             // screen, where the union box of merged nodes would overstate it
    std::uint32_t begin;     // its run is the octree's order()[begin, begin + count)
    std::uint32_t count;
    std::uint32_t step;         // rank r is run entry r * step mod count
    std::uint32_t stepInverse;  // and run entry j has rank j * stepInverse mod count
    std::array<std::uint32_t, kLevels> levelSlot;  // where its ranks of each level begin in the buffers
  };

  // Over the octree's points; `pagePoints` is for tests. The table is filled on every core.
  explicit DrawOrder(std::shared_ptr<const spatial::Octree> octree, std::uint32_t pagePoints = kPagePoints);

  [[nodiscard]] std::uint32_t size() const { return static_cast<std::uint32_t>(m_slotOf.size()); }
  [[nodiscard]] std::span<const Page> pages() const { return m_pages; }
  // Where a point is drawn; which point is drawn at a slot; which page a slot is in.
  [[nodiscard]] std::uint32_t slotOf(std::uint32_t point) const { return m_slotOf[point]; }
  [[nodiscard]] std::uint32_t pointAt(std::uint32_t slot) const;
  [[nodiscard]] std::size_t pageOf(std::uint32_t slot) const;
  // A page's point of rank r, and its slot.
  [[nodiscard]] std::uint32_t pointOfRank(const Page& page, std::uint32_t rank) const {
    return m_octree->order()[runEntry(page, rank)];
  }
  [[nodiscard]] std::uint32_t slotOfRank(const Page& page, std::uint32_t rank) const {
    int level = 0;
    while (rank >= levelEnd(page.count, level)) ++level;
    return page.levelSlot[level] + (rank - levelEnd(page.count, level - 1));
  }
  // The slots of a page's ranks [from, to): f(firstSlot, count) for each level they reach.
  template <typename F>
  void forEachRange(const Page& page, std::uint32_t from, std::uint32_t to, F&& f) const {
    for (int level = 0; level < kLevels && from < to; ++level) {
      const std::uint32_t lo = levelEnd(page.count, level - 1), hi = levelEnd(page.count, level);
      if (from >= hi) continue;
      const std::uint32_t end = std::min(to, hi);
      f(page.levelSlot[level] + (from - lo), end - from);
      from = end;
    }
  }
  // How many of a page's first ranks are in slots below `filled` (what buffers filled that far
  // hold of it: always a first few ranks, the levels being in order).
  [[nodiscard]] std::uint32_t ranksBelow(const Page& page, std::uint32_t filled) const {
    std::uint32_t ranks = 0;
    for (int level = 0; level < kLevels; ++level) {
      const std::uint32_t length = levelEnd(page.count, level) - levelEnd(page.count, level - 1);
      if (filled >= page.levelSlot[level] + length) {
        ranks += length;
      } else {
        if (filled > page.levelSlot[level]) ranks += filled - page.levelSlot[level];
        break;
      }
    }
    return ranks;
  }

  // out[i] = values[pointAt(first + i)] for the `count` slots from `first`, page by page (on every
  // core when there are many); all of them in one pass over each page's run in order, its values'
  // reads then near each other in space.
  template <typename T>
  void gather(std::span<const T> values, std::uint32_t first, std::uint32_t count, T* out) const;
  // The same of a point's flag (1 or 0), from a bit a point.
  void gather(const std::vector<bool>& flags, std::uint32_t first, std::uint32_t count, std::uint8_t* out) const;
  template <typename T>
  [[nodiscard]] core::Array<T> permuted(std::span<const T> values) const {
    core::Array<T> out;
    out.resize(size());  // every slot is written
    gather(values, 0, size(), out.data());
    return out;
  }

  // ---- what a frame draws ----
  struct Visible {
    std::uint32_t page;
    float depth;   // of the page's centre before the camera (1 for a parallel projection)
    float area;    // the page's size on screen (extent over depth squared), relative units
    std::uint32_t share = 0;  // how many of its first slots the frame draws
  };
  // The pages `localToClip` (a view-projection of local coordinates) sees, with nothing above
  // maxZ; nearest first.
  [[nodiscard]] std::vector<Visible> visiblePages(const Eigen::Matrix4f& localToClip, float maxZ) const;
  // Gives each visible page its share of `budget` points: in proportion to its area, at most its
  // count, the shares summing to at most the budget (to all the counts when they fit). Returns
  // whether the budget, not the pages, set the shares.
  bool shareBudget(std::span<Visible> visible, std::size_t budget) const;

 private:
  [[nodiscard]] std::uint32_t runEntry(const Page& page, std::uint32_t rank) const {
    return page.begin + static_cast<std::uint32_t>(std::uint64_t{rank} * page.step % page.count);
  }
  // Each slot of [first, first + count) -> f(slot, point), page by page, level by level.
  template <typename F>
  void forEachSlot(std::uint32_t first, std::uint32_t count, F&& f) const;
  // Every point -> f(point, slot), each page's run read in order, on every core.
  template <typename F>
  void forEachPointsSlot(F&& f) const;
  // The level and the page a slot is in.
  [[nodiscard]] std::pair<int, std::size_t> locate(std::uint32_t slot) const;

  std::shared_ptr<const spatial::Octree> m_octree;  // its order() is the runs
  std::vector<Page> m_pages;
  std::array<std::uint32_t, kLevels + 1> m_levelStart{};  // the slots of level k: [start[k], start[k + 1])
  core::Array<std::uint32_t> m_slotOf;
};

}  // namespace pcan::gui

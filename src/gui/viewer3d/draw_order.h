#pragma once
// The order the 3D view draws points in, and what a frame draws of it (issue 14's level of
// detail: "a stride over each visible node's run, nearer nodes denser").
//
// Pages: the octree's runs (spatial/octree.h: a node's points are one run of its Morton order)
// cut into pages of at most kPagePoints, each a box in space: nodes small enough are taken whole,
// and neighbouring small ones are merged. A page's slots are its run in another order, in which
// any first k points are an even k/n of the page: slot r of the page holds run entry
// r * step mod n, step about n times the golden ratio's fraction (coprime to n), so the first k
// entries fall at near-equal gaps along the run (the three-gap theorem), and a run in Morton order
// walks the whole cell. Point -> slot is a table; slot -> point is computed.
//
// A frame: the pages a camera sees (a page wholly outside the view, or above the ceiling cut,
// is not drawn at all) share the point budget in proportion to the area they cover on screen, a
// page getting at most all of its points; so nearer pages are drawn denser and the points on
// screen are about evenly dense. A still camera then completes the visible pages, nearest first.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/array.h"
#include "spatial/octree.h"

namespace pcan::gui {

class DrawOrder {
 public:
  static constexpr std::uint32_t kPagePoints = 1u << 15;

  struct Page {
    spatial::Aabb bounds;    // of its points, local coordinates
    float extent;            // the sum of its octree nodes' squared box diagonals, m^2: its size on
                             // screen, where the union box of merged nodes would overstate it
    std::uint32_t begin;     // its slots are [begin, begin + count), as its run in the octree's order
    std::uint32_t count;
    std::uint32_t step;      // slot begin + r holds run entry begin + (r * step mod count)
    std::uint32_t stepInverse;  // and run entry begin + j is at slot begin + (j * stepInverse mod count)
  };

  DrawOrder() = default;
  // Over the octree's points; `pagePoints` is for tests. The table is filled on every core.
  explicit DrawOrder(std::shared_ptr<const spatial::Octree> octree, std::uint32_t pagePoints = kPagePoints);

  [[nodiscard]] std::uint32_t size() const { return static_cast<std::uint32_t>(m_slotOf.size()); }
  [[nodiscard]] std::span<const Page> pages() const { return m_pages; }
  // Where a point is drawn; which point is drawn at a slot; which page a slot is in.
  [[nodiscard]] std::uint32_t slotOf(std::uint32_t point) const { return m_slotOf[point]; }
  [[nodiscard]] std::uint32_t pointAt(std::uint32_t slot) const;
  [[nodiscard]] std::size_t pageOf(std::uint32_t slot) const;

  // out[i] = values[pointAt(first + i)] for the `count` slots from `first`: page by page, so that
  // the reads follow the octree's order and the writes stay within a page (on every core when
  // there are many).
  template <typename T>
  void gather(std::span<const T> values, std::uint32_t first, std::uint32_t count, T* out) const;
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

  std::shared_ptr<const spatial::Octree> m_octree;  // its order() is the runs
  std::vector<Page> m_pages;
  core::Array<std::uint32_t> m_slotOf;
};

}  // namespace pcan::gui

#pragma once
// RegionDrag: region growing on a panoramic map as a person does it (thesis 5.6.2; issue 15):
// press on a seed pixel, then drag, the threshold following the mouse, the region shown at every
// step; the selection is the region met with the selection as it was at the press (Shift adds,
// Alt subtracts, ...), so dragging back shrinks it again. The window, the latency benchmark and
// the annotation benchmark drive the same object.
//
// The map's region hierarchy comes from the document's index cache (built ahead of the press by
// IndexCache::prepareRegionHierarchies, or here if it was not). A step that leaves the region as
// it was does nothing: the region changes only where the hierarchy's thresholds are.
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/error.h"
#include "document/document.h"
#include "selection/region_growing.h"

namespace pcan::document {

class RegionDrag {
 public:
  // Seeds the region at map `map`'s pixel `mapPixel` (row * cols + col). Normal mode needs a valid
  // seed (a point with a normal). The selection is unchanged until the first dragTo.
  [[nodiscard]] static core::Result<RegionDrag> start(Document& doc, std::size_t map, std::uint32_t mapPixel,
                                                      selection::Similarity similarity, selection::CombineMode mode);
  // The region at `threshold` (RGB units or degrees) met with the selection of the press becomes
  // the selection. Whether it changed.
  bool dragTo(double threshold);
  [[nodiscard]] std::size_t map() const { return m_map; }
  [[nodiscard]] selection::Similarity similarity() const { return m_growth.similarity(); }
  [[nodiscard]] std::size_t regionPixels() const { return m_regionPixels; }  // at the last dragTo

 private:
  RegionDrag(Document& doc, std::size_t map, selection::RegionGrowth growth, selection::CombineMode mode)
      : m_doc(&doc), m_map(map), m_growth(std::move(growth)), m_mode(mode), m_base(doc.selection()) {}
  Document* m_doc;
  std::size_t m_map;
  selection::RegionGrowth m_growth;
  selection::CombineMode m_mode;
  TemporarySelection m_base;
  std::size_t m_regionPixels = std::numeric_limits<std::size_t>::max();
};

}  // namespace pcan::document

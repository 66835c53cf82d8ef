#include "gui/viewer3d/draw_order.h"

#include <algorithm>

namespace pcan::gui {

LevelOfDetailOrder::LevelOfDetailOrder(std::uint32_t pointCount) : m_count(pointCount) {
  const std::uint32_t fullBlocks = pointCount / kBlock, rest = pointCount % kBlock;
  m_firstSlot[0] = 0;
  for (std::uint32_t k = 0; k < kBlock; ++k) {
    // Every full block has offset reversed(k); the last, partial block only if it reaches it.
    const std::uint32_t blocksWithIt = fullBlocks + (reversed(k) < rest ? 1 : 0);
    m_firstSlot[k + 1] = m_firstSlot[k] + blocksWithIt;
  }
  for (std::uint32_t o = 0; o < kBlock; ++o) m_slotOfOffset[o] = m_firstSlot[reversed(o)];
}

std::uint32_t LevelOfDetailOrder::pointAt(std::uint32_t slot) const {
  const auto k = static_cast<std::uint32_t>(std::upper_bound(m_firstSlot.begin(), m_firstSlot.end(), slot) -
                                            m_firstSlot.begin() - 1);
  return (slot - m_firstSlot[k]) * kBlock + reversed(k);
}

}  // namespace pcan::gui

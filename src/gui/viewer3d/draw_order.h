#pragma once
// The order the 3D view draws points in, so that any first k of them are an even k/n of the cloud
// (issue 14's level of detail): while the camera moves the view draws a prefix within its point
// budget, and once it stops it draws the rest, a chunk a frame, over what is already there.
//
// The cloud is cut into blocks of 1024 consecutive points (scan or file order, which is spatially
// coherent); the order takes offset 0 of every block, then offset 512, then 256 and 768, ... (the
// bit-reversed offsets), so each prefix thins every block alike instead of leaving parts out.
// The view's buffers hold the points in this order (a prefix is one glDrawArrays, and the buffers
// can be uploaded a prefix at a time); slotOf() says where a point is, in constant time and memory.

#include <array>
#include <cstdint>
#include <vector>

#include "core/array.h"

namespace pcan::gui {

class LevelOfDetailOrder {
 public:
  explicit LevelOfDetailOrder(std::uint32_t pointCount = 0);
  [[nodiscard]] std::uint32_t size() const { return m_count; }
  // Where point `point` is drawn in the order, and which point is drawn at `slot`.
  [[nodiscard]] std::uint32_t slotOf(std::uint32_t point) const {
    return m_slotOfOffset[point & (kBlock - 1)] + (point >> kBlockBits);
  }
  [[nodiscard]] std::uint32_t pointAt(std::uint32_t slot) const;
  // `values` (one per point) in the order.
  template <typename T, typename Source>
  [[nodiscard]] core::Array<T> permuted(const Source& values) const {
    core::Array<T> out;
    out.resize(m_count);  // every slot is written below
    for (std::uint32_t k = 0; k < kBlock; ++k) {
      const std::uint32_t offset = reversed(k);
      for (std::uint32_t s = m_firstSlot[k], b = 0; s < m_firstSlot[k + 1]; ++s, ++b) out[s] = values[b * kBlock + offset];
    }
    return out;
  }

  static constexpr unsigned kBlockBits = 10;
  static constexpr std::uint32_t kBlock = 1u << kBlockBits;
  // Bit reversal within a block offset; it is its own inverse (offset <-> rank).
  [[nodiscard]] static std::uint32_t reversed(std::uint32_t v) {
    std::uint32_t r = 0;
    for (unsigned b = 0; b < kBlockBits; ++b, v >>= 1) r = (r << 1) | (v & 1);
    return r;
  }

 private:
  std::uint32_t m_count = 0;
  // firstSlot[k]: where the points of the k-th offset taken (bit-reversed k) begin.
  std::array<std::uint32_t, kBlock + 1> m_firstSlot{};
  // slotOfOffset[o]: the slot of the point at offset o of the first block (firstSlot[reversed(o)]);
  // slotOf is called for every point of a change, millions after a segmentation.
  std::array<std::uint32_t, kBlock> m_slotOfOffset{};
};

}  // namespace pcan::gui

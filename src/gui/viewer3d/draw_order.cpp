#include "gui/viewer3d/draw_order.h"

namespace pcan::gui {

namespace {

constexpr unsigned kBlockBits = 10;
constexpr std::uint32_t kBlock = 1u << kBlockBits;

std::uint32_t reversedBits(std::uint32_t v) {
  std::uint32_t r = 0;
  for (unsigned b = 0; b < kBlockBits; ++b, v >>= 1) r = (r << 1) | (v & 1);
  return r;
}

}  // namespace

std::vector<std::uint32_t> levelOfDetailOrder(std::uint32_t pointCount) {
  std::vector<std::uint32_t> order;
  order.reserve(pointCount);
  const std::uint64_t blocks = (std::uint64_t{pointCount} + kBlock - 1) / kBlock;
  for (std::uint32_t k = 0; k < kBlock; ++k) {
    const std::uint32_t offset = reversedBits(k);
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const std::uint64_t i = b * kBlock + offset;
      if (i < pointCount) order.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return order;
}

}  // namespace pcan::gui

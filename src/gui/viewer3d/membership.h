#pragma once
// A point's group and whether it is selected, as the one vertex attribute the 3D view keeps for
// them: 16 bits while every group id fits in 15 (bit 15 the selection, 0x7FFF no group), else 32
// (bit 31, 0x7FFFFFFF). Software OpenGL keeps vertex buffers in the process's memory: at 48.5 M
// points the 2 bytes instead of a 4-byte group id and a selection byte are 0.14 GB of the window's.
//
// Example: narrow, group 3 selected is 0x8003; no group, not selected, 0x7FFF. Wide (once a group
// id reaches 0x7FFF, as ids keep rising over many segmentations), 0x80000003 and 0x7FFFFFFF.

#include <cstdint>

#include "core/labelling.h"

namespace pcan::gui {

struct Membership {
  bool wide = false;

  // Narrow holds ids below this (0x7FFF itself is "no group").
  static constexpr std::uint32_t kNarrowGroups = 0x7FFF;
  [[nodiscard]] static bool fitsNarrow(std::uint32_t nextGroupId) { return nextGroupId <= kNarrowGroups; }

  [[nodiscard]] std::size_t bytes() const { return wide ? 4 : 2; }
  [[nodiscard]] std::uint32_t selectedBit() const { return wide ? 0x80000000u : 0x8000u; }
  [[nodiscard]] std::uint32_t noGroup() const { return selectedBit() - 1; }
  [[nodiscard]] std::uint32_t encode(std::uint32_t group, bool selected) const {
    return (group == core::kNoGroup ? noGroup() : group) | (selected ? selectedBit() : 0);
  }
};

}  // namespace pcan::gui

#pragma once
// Labelling: the whole annotation as plain data, what GLF + SLF store and load (docs/formats.md).
// The annotation module (issue 5) builds its live, undoable state from this and back.
//
// Invariants checked by validate(): group ids are unique; every per-point entry is kNoGroup or the
// id of a group; a point is in at most one group by construction (one entry per point); invalid
// pixels name existing maps and pixels.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/array.h"
#include "core/error.h"
#include "core/primitive.h"
#include "core/vec.h"

namespace pcan::core {

inline constexpr std::uint32_t kNoGroup = 0xFFFFFFFFu;

struct InvalidPixelRef {
  std::uint16_t map = 0;
  std::uint32_t pixel = 0;  // row * cols + col
  friend bool operator==(const InvalidPixelRef&, const InvalidPixelRef&) = default;
};

struct GroupRecord {
  std::uint32_t id = 0;
  std::string name;   // default "Group_<id>"; shown in the group list
  std::string label;  // semantic label, empty when unlabelled
  Rgb8 colour{200, 200, 200};
  bool isLocked = false;
  bool isVisible = true;
  bool isSelected = false;
  std::optional<Primitive> primitive;
  std::vector<InvalidPixelRef> invalidPixels;  // exempt from the one-group rule (thesis 5.5.1)

  friend bool operator==(const GroupRecord&, const GroupRecord&) = default;
};

struct Labelling {
  std::vector<GroupRecord> groups;
  Array<std::uint32_t> pointGroup;  // one entry per point: a group id or kNoGroup

  [[nodiscard]] const GroupRecord* findGroup(std::uint32_t id) const;
  // pointCount: the dataset's; mapPixelCounts: rows*cols of each map (empty for PLY datasets).
  [[nodiscard]] Status validate(std::size_t pointCount, const std::vector<std::uint64_t>& mapPixelCounts) const;

  friend bool operator==(const Labelling&, const Labelling&) = default;
};

}  // namespace pcan::core

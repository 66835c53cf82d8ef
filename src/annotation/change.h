#pragma once
// Change: one undoable step of the annotation, as what it changed (issue 5: store what changed,
// not copies of the state). Applied forward it is the operation, backward its undo. The journal
// (journal.h) writes the same records, so a replay is the same code as a redo.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "annotation/group.h"
#include "core/array.h"

namespace pcan::annotation {

// A group's attributes before and after the step; nullopt where it did not exist.
struct GroupEdit {
  std::uint32_t id = 0;
  std::optional<GroupAttributes> before, after;
  friend bool operator==(const GroupEdit&, const GroupEdit&) = default;
};

// Invalid pixels that the step added to (or removed from) one group.
struct PixelEdit {
  std::uint32_t group = 0;
  bool added = true;
  std::vector<core::InvalidPixelRef> pixels;  // sorted, each one really added (removed)
  friend bool operator==(const PixelEdit&, const PixelEdit&) = default;
};

struct Change {
  std::string description;  // for an Undo menu: "add 1 203 points to Group_4"
  std::vector<GroupEdit> groups;
  // Points whose group changed: points[i] went from before[i] to after[i] (group ids or kNoGroup).
  core::Array<std::uint32_t> points, before, after;  // huge pages: a step may move millions
  std::vector<PixelEdit> pixels;
  std::uint32_t nextIdBefore = 1, nextIdAfter = 1;  // the id the next new group gets

  [[nodiscard]] bool empty() const { return groups.empty() && points.empty() && pixels.empty(); }
  [[nodiscard]] std::size_t bytes() const;  // about, for the history's memory bound
  friend bool operator==(const Change&, const Change&) = default;
};

// The change that undoes `change`: before and after swapped, pixel edits reversed and flipped.
// A journal records an undo as the inverted change, so replaying is applying forward only.
[[nodiscard]] Change inverted(Change change);

}  // namespace pcan::annotation

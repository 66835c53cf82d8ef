#pragma once
// A group of the live annotation (issue 5; thesis 5.5.1): what the group list shows and edits.
// Which points a group holds is not here: Annotation keeps one group id per point, so a point is
// in at most one group by construction and moving points costs one write each.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/labelling.h"
#include "core/primitive.h"
#include "core/vec.h"

namespace pcan::annotation {

struct GroupAttributes {
  std::string name;   // "Group_<id>" unless renamed
  std::string label;  // semantic label; empty: unlabelled
  core::Rgb8 colour{200, 200, 200};
  bool locked = false;    // its points are never moved to another group
  bool visible = true;
  bool selected = false;  // in the group list's selection (union, labelling several at once)
  std::optional<core::Primitive> primitive;

  friend bool operator==(const GroupAttributes&, const GroupAttributes&) = default;
};

struct Group {
  GroupAttributes attributes;
  std::vector<core::InvalidPixelRef> invalidPixels;  // sorted by (map, pixel); exempt from the one-group rule
  std::size_t pointCount = 0;
};

// (map, pixel) order, the order Group::invalidPixels keeps.
[[nodiscard]] inline bool pixelBefore(const core::InvalidPixelRef& a, const core::InvalidPixelRef& b) {
  return a.map != b.map ? a.map < b.map : a.pixel < b.pixel;
}

}  // namespace pcan::annotation

#pragma once
// Each point's group once a change is made, without making it: what a view prepares on a worker
// for a step planned there (Annotation::planCreateGroups), so that the window's thread only
// swaps the prepared picture in when the step is made.

#include <cstdint>
#include <span>

#include "annotation/change.h"
#include "core/array.h"

namespace pcan::annotation {

// `pointGroups` (one per point, as Annotation::pointGroups() has it before `change`) with each
// change.points[i] in change.after[i]. Example: groups {7, none, 7} and a change moving point 1
// from none to 9 give {7, 9, 7}.
[[nodiscard]] core::Array<std::uint32_t> pointGroupsAfter(std::span<const std::uint32_t> pointGroups,
                                                          const Change& change);

}  // namespace pcan::annotation

#pragma once
// The temporary selection (thesis 5.5.1): what the tools picked and no group holds yet, points
// and invalid pixels, before a person puts it into a group, a new group, or out of every group.
// A tool's answer meets it by replace / add / subtract / intersect (selection/combine.h).

#include <cstdint>
#include <vector>

#include "core/labelling.h"
#include "selection/combine.h"

namespace pcan::document {

struct TemporarySelection {
  std::vector<std::uint32_t> points;            // sorted, unique
  std::vector<core::InvalidPixelRef> pixels;    // sorted by (map, pixel), unique

  [[nodiscard]] bool empty() const { return points.empty() && pixels.empty(); }
  friend bool operator==(const TemporarySelection&, const TemporarySelection&) = default;
};

// `current` met by a tool's `result` (both sorted and unique; so is the answer).
[[nodiscard]] TemporarySelection combine(const TemporarySelection& current, const TemporarySelection& result,
                                         selection::CombineMode mode);

}  // namespace pcan::document

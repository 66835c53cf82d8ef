#pragma once
// A global segmentation's result in the annotation (issue 6): the points it looks at, and each
// detected plane as a new group `Plane_<k>` carrying its plane primitive (n, d), its points taken
// from unlocked groups by the one-group rule, the whole result one undo step.

#include <cstdint>
#include <vector>

#include "annotation/annotation.h"
#include "core/error.h"
#include "segmentation/plane_detection.h"

namespace pcan::segmentation {

enum class SegmentScope {
  AllButLocked,    // every point but those of locked groups (the default: they would be refused)
  All,             // every point
  SelectedGroups,  // the points of the groups selected in the group list
};

[[nodiscard]] std::vector<std::uint32_t> pointsInScope(const annotation::Annotation& annotation, SegmentScope scope);

// Returns the new groups' ids, largest plane first; `refusedLocked` counts points left in locked groups.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> addPlaneGroups(annotation::Annotation& annotation,
                                                                      const PlaneDetection& detection,
                                                                      std::size_t* refusedLocked = nullptr);

}  // namespace pcan::segmentation

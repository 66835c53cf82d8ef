#pragma once
// Segmentation results in the annotation (issue 6), each one undo step, points taken from
// unlocked groups by the one-group rule: a global segmentation's planes as groups `Plane_<k>`
// carrying their plane primitive (n, d), and an accepted local fit as a group `<Type>_<k>` of its
// inliers (so the groups it was fitted on keep only the outliers, unless locked).

#include <cstdint>
#include <vector>

#include "annotation/annotation.h"
#include "core/error.h"
#include "segmentation/plane_detection.h"
#include "segmentation/shape_fitting.h"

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

// The accepted fit of `report` (its type must have been found): returns the new group's id.
[[nodiscard]] core::Result<std::uint32_t> acceptFit(annotation::Annotation& annotation, const FitReport& report,
                                                    core::PrimitiveType type, std::size_t* refusedLocked = nullptr);

}  // namespace pcan::segmentation

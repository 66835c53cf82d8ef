#pragma once
// Segmentation results in the annotation (issue 6), each one undo step, points taken from
// unlocked groups by the one-group rule: a global segmentation's planes as groups `Plane_<k>`
// carrying their plane primitive (n, d), and an accepted local fit as a group `<Type>_<k>` of its
// inliers (so the groups it was fitted on keep only the outliers, unless locked).

#include <cstdint>
#include <vector>

#include "annotation/annotation.h"
#include "core/array.h"
#include "core/error.h"
#include "segmentation/plane_detection.h"
#include "segmentation/shape_fitting.h"

namespace pcan::segmentation {

enum class SegmentScope {
  Unlabelled,      // the default: points nobody has labelled yet (in no group, or in an unlocked group without a label)
  AllButLocked,    // every point but those of locked groups
  All,             // every point (those of locked groups are detected on but stay where they are)
  SelectedGroups,  // the points of the groups selected in the group list
};

// The ids in scope, ascending. A core::Array sized once: the window reads the scope on its own
// thread, and a vector grown point by point spent 100 ms there at 5.8 M points on fresh pages.
[[nodiscard]] core::Array<std::uint32_t> pointsInScope(const annotation::Annotation& annotation, SegmentScope scope);

// What a detection became in the annotation. A plane's points in locked groups stay there, and a
// point two planes share goes to the larger; a plane left with no point is not made a group at
// all, so no group is ever created empty.
struct PlaneGroups {
  std::vector<std::uint32_t> groups;  // the new groups' ids, largest plane first
  std::vector<std::size_t> planes;    // the index in detection.planes of each
  std::size_t refusedLocked = 0;      // planes' points left in locked groups
  std::size_t droppedPlanes = 0;      // planes whose every point is locked or in a larger plane
  std::vector<std::uint32_t> emptied; // groups that held points before and gave all of them to the planes
};
[[nodiscard]] core::Result<PlaneGroups> addPlaneGroups(annotation::Annotation& annotation,
                                                       const PlaneDetection& detection);

// addPlaneGroups in two halves, for a window that must not wait: the plan only reads the
// annotation (a worker may make it while nothing edits the annotation: millions of points to
// move); committing it is the one step, refused if the annotation changed since it was planned.
struct PlannedPlaneGroups {
  annotation::Change change;  // empty when no plane kept a point
  PlaneGroups groups;         // without ids and emptied groups, known once committed
  std::uint64_t plannedAt = 0;  // the annotation's changeCount() it was planned on
};
[[nodiscard]] core::Result<PlannedPlaneGroups> planPlaneGroups(const annotation::Annotation& annotation,
                                                               const PlaneDetection& detection);
[[nodiscard]] core::Result<PlaneGroups> commitPlaneGroups(annotation::Annotation& annotation,
                                                          PlannedPlaneGroups planned);

// The accepted fit of a selection of points (`report`, whose type must have been found): a new
// group `<Type>_<k>` of its inliers, carrying the label they share when every one of them was in
// groups of that one label. Refused when none of them can move (all in locked groups).
[[nodiscard]] core::Result<std::uint32_t> acceptFit(annotation::Annotation& annotation, const FitReport& report,
                                                    core::PrimitiveType type, std::size_t* refusedLocked = nullptr);

// The accepted fit of a whole group `id`, in place: the group keeps its name, label, colour and
// every point (the outliers' distances show in the error colouring) and gets the primitive. One
// undo step; refused for a locked group.
[[nodiscard]] core::Status acceptFitInPlace(annotation::Annotation& annotation, std::uint32_t id,
                                            const FitReport& report, core::PrimitiveType type);

}  // namespace pcan::segmentation

#pragma once
// The first view of a cloud, for `pcannotate render` and the window's first frame: the whole cloud
// framed from above at an angle, so a room shows its inside. A scan taken indoors (some scanner
// stands inside the cloud's bounding box, below its top; or, for a cloud without scanners such as
// a PLY, its top tenth covers most of its footprint as its bottom tenth does: a ceiling over a
// floor) has its ceiling cut away; an aerial or outdoor cloud is shown whole.
//
// Example: the simulated room (floor at z = 0, ceiling at 2.8 m, scanners at 1.5 m) gives a
// camera south of the room looking down at 50 degrees, and maxZ 2.52 (the top 10 % left out).

#include <optional>

#include "core/dataset.h"
#include "selection/camera.h"

namespace pcan::selection {

struct Overview {
  Camera camera;
  std::optional<double> maxZ;  // global z above which points are left out (the ceiling), if any
};

// `maxZ`, when given, replaces the automatic ceiling cut (and the framing follows it). A cloud with
// no points, or no finite one, gets a camera on the origin.
[[nodiscard]] Overview overviewCamera(const core::Dataset& dataset, int width, int height,
                                      std::optional<double> maxZ = std::nullopt);

}  // namespace pcan::selection

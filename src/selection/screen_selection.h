#pragma once
// Screen-space selection tools (issue 4, tools 1, 3, 4 and 5; thesis 5.5.2), one shot: the points
// whose projection falls inside a rectangle, a free-form polygon or a brush stroke drawn on screen,
// and the point under the cursor. Each builds a ScreenIndex (screen_index.h, where "visible only"
// is defined) over its own screen bounds and asks it; the GUI keeps one index per camera instead
// and asks it on every mouse move. A pixel belongs to a shape when its centre does
// (screen_spans.h).
//
// Rectangle: the thesis's frustum, whose near and far planes sit at the smallest and largest depth
// of the points inside (reported back; `depthRange` narrows it, the thesis's adjustable depth).
// Candidates come from the octree's frustum query of the tool's screen bounds; answers are exact
// against projecting every point (tests/selection/screen_selection_test.cpp does that). A
// rectangle at every depth needs no index at all: its candidates are projected once and kept or not.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"
#include "selection/camera.h"
#include "selection/screen_index.h"
#include "spatial/octree.h"

namespace pcan::selection {

struct ScreenOptions : ViewOptions {
  DepthRange depthRange;
};

// [x0, x1] x [y0, y1] in pixels (either corner first). A rectangle without area selects nothing.
[[nodiscard]] core::Result<ScreenSelection> selectRectangle(const Camera& camera, const core::PointCloud& cloud,
                                                            const spatial::Octree& tree, double x0, double y0,
                                                            double x1, double y1, const ScreenOptions& options = {});

// The same into `into`; at every depth the memory of `into` and of `candidates` (the octree's
// points of the rectangle's frustum) is reused from call to call: a drag asks on every move.
[[nodiscard]] core::Status selectRectangle(const Camera& camera, const core::PointCloud& cloud,
                                           const spatial::Octree& tree, double x0, double y0, double x1, double y1,
                                           const ScreenOptions& options, std::vector<std::uint32_t>& candidates,
                                           ScreenSelection& into);

// Vertices in pixels, closed implicitly; fewer than 3 select nothing.
[[nodiscard]] core::Result<ScreenSelection> selectLasso(const Camera& camera, const core::PointCloud& cloud,
                                                        const spatial::Octree& tree,
                                                        std::span<const Eigen::Vector2d> polygon,
                                                        const ScreenOptions& options = {});

// Brush: the points whose pixel centre lies within radiusPx of the cursor's path (a polyline of
// at least one vertex; one vertex is a round brush).
[[nodiscard]] core::Result<ScreenSelection> selectBrush(const Camera& camera, const core::PointCloud& cloud,
                                                        const spatial::Octree& tree,
                                                        std::span<const Eigen::Vector2d> path, double radiusPx,
                                                        const ScreenOptions& options = {});

// The visible point nearest the camera among those whose projection lies within tolerancePx of
// (x, y), of those `drawn` draws (ViewOptions::drawn); nullopt when there is none.
[[nodiscard]] core::Result<std::optional<std::uint32_t>> pickPoint(const Camera& camera, const core::PointCloud& cloud,
                                                                   const spatial::Octree& tree, double x, double y,
                                                                   double tolerancePx = 4, const ViewOptions& drawn = {});

}  // namespace pcan::selection

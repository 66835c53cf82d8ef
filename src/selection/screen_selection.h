#pragma once
// Screen-space selection tools (issue 4, tools 1, 3, 4 and 5; thesis 5.5.2): the points whose
// projection falls inside a rectangle, a free-form polygon or a brush stroke drawn on screen, and
// the point under the cursor.
//
// Visible points only, by default: a point counts only if nothing drawn in front of it covers its
// pixel, as a user sees it. Each point covers the (2r + 1)^2 pixels around its own pixel, r =
// floor(pointSizePx / 2) (the drawn point size); a pixel's front depth is the smallest depth of the
// points covering it; a point is visible when its depth is at most its pixel's front depth plus
// depthToleranceM (points on the same surface stay visible). `visibleOnly = false` selects
// through, at every depth.
//
// Rectangle: the thesis's frustum, whose near and far planes sit at the smallest and largest depth
// of the points inside (reported back; `depthRange` narrows it, the thesis's adjustable depth).
// Lasso: a point is inside when the centre of its pixel is inside the polygon by the even-odd rule,
// so self-crossing polygons are well defined. The polygon is rasterised once, so its edge count
// does not multiply the per-point cost.
// Candidates come from the octree's frustum query of the tool's screen bounds; answers are exact
// against projecting every point (tests/selection/screen_selection_test.cpp does that).

#include <Eigen/Core>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"
#include "selection/camera.h"
#include "spatial/octree.h"

namespace pcan::selection {

struct ScreenOptions {
  bool visibleOnly = true;
  double pointSizePx = 3;
  double depthToleranceM = 0.05;
  std::optional<std::pair<double, double>> depthRange;  // metres in front of the camera
};

struct ScreenSelection {
  std::vector<std::uint32_t> ids;              // sorted
  double nearestDepth = 0, farthestDepth = 0;  // of the selected points; 0 when none
};

// [x0, x1] x [y0, y1] in pixels (either corner first). An empty rectangle selects nothing.
[[nodiscard]] core::Result<ScreenSelection> selectRectangle(const Camera& camera, const core::PointCloud& cloud,
                                                            const spatial::Octree& tree, double x0, double y0,
                                                            double x1, double y1, const ScreenOptions& options = {});

// Vertices in pixels, closed implicitly; fewer than 3 select nothing.
[[nodiscard]] core::Result<ScreenSelection> selectLasso(const Camera& camera, const core::PointCloud& cloud,
                                                        const spatial::Octree& tree,
                                                        std::span<const Eigen::Vector2d> polygon,
                                                        const ScreenOptions& options = {});

// Brush: the points whose pixel centre lies within radiusPx of the cursor's path (a polyline of
// at least one vertex; one vertex is a round brush). Rasterised once, like the lasso.
[[nodiscard]] core::Result<ScreenSelection> selectBrush(const Camera& camera, const core::PointCloud& cloud,
                                                        const spatial::Octree& tree,
                                                        std::span<const Eigen::Vector2d> path, double radiusPx,
                                                        const ScreenOptions& options = {});

// The visible point nearest the camera among those whose projection lies within tolerancePx of
// (x, y); nullopt when there is none.
[[nodiscard]] core::Result<std::optional<std::uint32_t>> pickPoint(const Camera& camera, const core::PointCloud& cloud,
                                                                   const spatial::Octree& tree, double x, double y,
                                                                   double tolerancePx = 4);

}  // namespace pcan::selection

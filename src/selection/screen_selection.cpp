#include "selection/screen_selection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pcan::selection {

namespace {

PixelBox viewportOf(const Camera& camera) { return {0, 0, camera.width - 1, camera.height - 1}; }

// The points on `spans` (screen_spans.h, inside the viewport), through an index of their bounding
// box. The index is kept per thread: a tool may run on every mouse move, and its buffers' fresh
// pages cost more than filling them.
void selectOnSpans(const Camera& camera, const core::PointCloud& cloud, const spatial::Octree& tree,
                   const std::vector<PixelSpan>& spans, const ScreenOptions& options, ScreenIndex& index,
                   ScreenSelection& into) {
  into.ids.clear();
  into.nearestDepth = into.farthestDepth = 0;
  if (spans.empty()) return;
  PixelBox bounds{spans.front().x0, spans.front().y, spans.front().x1 - 1, spans.front().y};
  for (const PixelSpan& s : spans) {
    bounds.x0 = std::min(bounds.x0, s.x0);
    bounds.x1 = std::max(bounds.x1, s.x1 - 1);
    bounds.y0 = std::min(bounds.y0, s.y);
    bounds.y1 = std::max(bounds.y1, s.y);
  }
  if (auto s = index.build(camera, cloud, tree, options, bounds); !s) return;  // the camera was validated
  index.select(spans, options.depthRange, into);
}

ScreenSelection selectOnSpans(const Camera& camera, const core::PointCloud& cloud, const spatial::Octree& tree,
                              const std::vector<PixelSpan>& spans, const ScreenOptions& options) {
  thread_local ScreenIndex index;
  ScreenSelection result;
  selectOnSpans(camera, cloud, tree, spans, options, index, result);
  return result;
}

}  // namespace

core::Result<ScreenSelection> selectRectangle(const Camera& camera, const core::PointCloud& cloud,
                                              const spatial::Octree& tree, double x0, double y0, double x1, double y1,
                                              const ScreenOptions& options) {
  if (auto s = camera.validate(); !s) return s.error();
  std::vector<PixelSpan> spans;
  rectangleSpans(x0, y0, x1, y1, viewportOf(camera), spans);
  return selectOnSpans(camera, cloud, tree, spans, options);
}

core::Status selectRectangle(const Camera& camera, const core::PointCloud& cloud, const spatial::Octree& tree,
                             double x0, double y0, double x1, double y1, const ScreenOptions& options,
                             ScreenIndex& scratch, ScreenSelection& into) {
  if (auto s = camera.validate(); !s) return s;
  std::vector<PixelSpan> spans;
  rectangleSpans(x0, y0, x1, y1, viewportOf(camera), spans);
  selectOnSpans(camera, cloud, tree, spans, options, scratch, into);
  return {};
}

core::Result<ScreenSelection> selectLasso(const Camera& camera, const core::PointCloud& cloud,
                                          const spatial::Octree& tree, std::span<const Eigen::Vector2d> polygon,
                                          const ScreenOptions& options) {
  if (auto s = camera.validate(); !s) return s.error();
  std::vector<PixelSpan> spans;
  polygonSpans(polygon, viewportOf(camera), spans);
  return selectOnSpans(camera, cloud, tree, spans, options);
}

core::Result<ScreenSelection> selectBrush(const Camera& camera, const core::PointCloud& cloud,
                                          const spatial::Octree& tree, std::span<const Eigen::Vector2d> path,
                                          double radiusPx, const ScreenOptions& options) {
  if (auto s = camera.validate(); !s) return s.error();
  std::vector<PixelSpan> spans;
  strokeSpans(path, radiusPx, viewportOf(camera), spans);
  return selectOnSpans(camera, cloud, tree, spans, options);
}

core::Result<std::optional<std::uint32_t>> pickPoint(const Camera& camera, const core::PointCloud& cloud,
                                                     const spatial::Octree& tree, double x, double y,
                                                     double tolerancePx, const ViewOptions& drawn) {
  if (auto s = camera.validate(); !s) return s.error();
  std::optional<std::uint32_t> best;
  if (!std::isfinite(x) || !std::isfinite(y) || !(tolerancePx >= 0) || !std::isfinite(tolerancePx)) return best;
  const std::array<Eigen::Vector2d, 1> cursor{Eigen::Vector2d(x, y)};
  const PixelBox box = boundsOf(cursor, tolerancePx + 1, viewportOf(camera));
  if (box.empty()) return best;
  const Projector projector(camera, cloud);
  std::vector<std::uint32_t> ids;
  tree.frustumQuery(projector.frustumOf(box.x0 - 1.0, box.y0 - 1.0, box.x1 + 2.0, box.y1 + 2.0), ids);
  double nearest = std::numeric_limits<double>::infinity();
  for (const std::uint32_t id : ids) {
    if (!drawn.drawn(cloud, id)) continue;
    const auto s = projector.project(cloud.positions[id]);
    if (!s) continue;
    const double dx = s->x - x, dy = s->y - y;
    // The nearest wins; of equally near ones, the smallest id (the octree's order is not the ids').
    if (dx * dx + dy * dy <= tolerancePx * tolerancePx &&
        (s->depth < nearest || (s->depth == nearest && best && id < *best))) {
      nearest = s->depth;
      best = id;
    }
  }
  return best;
}

}  // namespace pcan::selection

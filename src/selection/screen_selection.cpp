#include "selection/screen_selection.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

PixelBox viewportOf(const Camera& camera) { return {0, 0, camera.width - 1, camera.height - 1}; }

PixelBox boundsOf(const std::vector<PixelSpan>& spans) {
  PixelBox bounds{spans.front().x0, spans.front().y, spans.front().x1 - 1, spans.front().y};
  for (const PixelSpan& s : spans) {
    bounds.x0 = std::min(bounds.x0, s.x0);
    bounds.x1 = std::max(bounds.x1, s.x1 - 1);
    bounds.y0 = std::min(bounds.y0, s.y);
    bounds.y1 = std::max(bounds.y1, s.y);
  }
  return bounds;
}

// The points on `spans` (screen_spans.h, inside the viewport), through an index of their bounding
// box. The index is kept per thread: a tool may run on every mouse move, and its buffers' fresh
// pages cost more than filling them.
ScreenSelection selectOnSpans(const Camera& camera, const core::PointCloud& cloud, const spatial::Octree& tree,
                              const std::vector<PixelSpan>& spans, const ScreenOptions& options) {
  if (spans.empty()) return {};
  thread_local ScreenIndex index;
  if (auto s = index.build(camera, cloud, tree, options, boundsOf(spans)); !s) return {};  // the camera was validated
  return index.select(spans, options.depthRange);
}

// A rectangle at every depth needs no bins: its pixels are its spans' bounding box. The octree's
// candidates of its frustum, sorted, are projected once on every core as the screen index projects
// them; each part of them keeps in place, at its front, those whose pixel is in the box and whose
// depth (in float, as the index keeps it) is in range, and the parts are joined in id order.
void selectThrough(const Camera& camera, const core::PointCloud& cloud, const spatial::Octree& tree,
                   const std::vector<PixelSpan>& spans, const ScreenOptions& options,
                   std::vector<std::uint32_t>& candidates, ScreenSelection& into) {
  into.ids.clear();
  into.nearestDepth = into.farthestDepth = 0;
  if (spans.empty()) return;
  const PixelBox box = boundsOf(spans);
  const Projector projector(camera, cloud);
  tree.frustumQuery(projector.frustumOf(box.x0 - 1.0, box.y0 - 1.0, box.x1 + 2.0, box.y1 + 2.0), candidates);
  sortUniqueIds(candidates, cloud.pointCount());
  const double lowest = options.depthRange ? options.depthRange->first : -std::numeric_limits<double>::infinity();
  const double highest = options.depthRange ? options.depthRange->second : std::numeric_limits<double>::infinity();
  struct Kept {
    std::size_t count = 0;
    double nearest = std::numeric_limits<double>::infinity(), farthest = -nearest;
  };
  constexpr std::size_t kPart = std::size_t{1} << 14;
  std::vector<Kept> kept((candidates.size() + kPart - 1) / kPart);
  tbb::parallel_for(std::size_t{0}, kept.size(), [&](std::size_t part) {
    const std::size_t begin = part * kPart, end = std::min(candidates.size(), begin + kPart);
    Kept& k = kept[part];
    constexpr std::size_t kBatch = 256;
    std::uint32_t ids[kBatch];
    double xs[kBatch], ys[kBatch], depths[kBatch];
    for (std::size_t first = begin; first < end; first += kBatch) {
      const std::size_t n = std::min(kBatch, end - first);
      std::copy_n(candidates.begin() + static_cast<std::ptrdiff_t>(first), n, ids);  // the front is written over
      projector.projectBatch(n, [&](std::size_t j) { return cloud.positions[ids[j]]; }, xs, ys, depths);
      for (std::size_t j = 0; j < n; ++j) {
        // Compared in double, as ScreenIndex does; clipped points have x NaN.
        if (!(xs[j] >= box.x0 && xs[j] < box.x1 + 1.0 && ys[j] >= box.y0 && ys[j] < box.y1 + 1.0)) continue;
        if (!options.drawn(cloud, ids[j])) continue;
        const double d = static_cast<float>(depths[j]);
        if (!(d >= lowest && d <= highest)) continue;
        candidates[begin + k.count++] = ids[j];
        k.nearest = std::min(k.nearest, d);
        k.farthest = std::max(k.farthest, d);
      }
    }
  });
  std::size_t total = 0;
  for (const Kept& k : kept) total += k.count;
  if (total == 0) return;
  // Grown by half again when it must grow: a drag's rectangle grows a little every move.
  if (total > into.ids.capacity()) into.ids.reserve(std::max(total, into.ids.capacity() * 3 / 2));
  double nearest = std::numeric_limits<double>::infinity(), farthest = -nearest;
  for (std::size_t part = 0; part < kept.size(); ++part) {
    const auto front = candidates.begin() + static_cast<std::ptrdiff_t>(part * kPart);
    into.ids.insert(into.ids.end(), front, front + static_cast<std::ptrdiff_t>(kept[part].count));
    nearest = std::min(nearest, kept[part].nearest);
    farthest = std::max(farthest, kept[part].farthest);
  }
  into.nearestDepth = nearest;
  into.farthestDepth = farthest;
}

}  // namespace

core::Result<ScreenSelection> selectRectangle(const Camera& camera, const core::PointCloud& cloud,
                                              const spatial::Octree& tree, double x0, double y0, double x1, double y1,
                                              const ScreenOptions& options) {
  std::vector<std::uint32_t> candidates;
  ScreenSelection result;
  if (auto s = selectRectangle(camera, cloud, tree, x0, y0, x1, y1, options, candidates, result); !s) return s.error();
  return result;
}

core::Status selectRectangle(const Camera& camera, const core::PointCloud& cloud, const spatial::Octree& tree,
                             double x0, double y0, double x1, double y1, const ScreenOptions& options,
                             std::vector<std::uint32_t>& candidates, ScreenSelection& into) {
  if (auto s = camera.validate(); !s) return s;
  std::vector<PixelSpan> spans;
  rectangleSpans(x0, y0, x1, y1, viewportOf(camera), spans);
  if (options.visibleOnly) {
    into = selectOnSpans(camera, cloud, tree, spans, options);
  } else {
    selectThrough(camera, cloud, tree, spans, options, candidates, into);
  }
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

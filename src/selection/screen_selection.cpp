#include "selection/screen_selection.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/array.h"
#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

struct Projected {
  std::uint32_t id;
  ScreenPoint at;
};

// A pixel window of the screen, clamped to the viewport.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // inclusive
  [[nodiscard]] bool empty() const { return x1 < x0 || y1 < y0; }
  [[nodiscard]] int width() const { return x1 - x0 + 1; }
  [[nodiscard]] int height() const { return y1 - y0 + 1; }
  [[nodiscard]] bool contains(int x, int y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

PixelBox pixelBox(const Camera& c, double x0, double y0, double x1, double y1, double margin) {
  PixelBox b;
  b.x0 = std::max(0, static_cast<int>(std::floor(std::min(x0, x1) - margin)));
  b.y0 = std::max(0, static_cast<int>(std::floor(std::min(y0, y1) - margin)));
  b.x1 = std::min(c.width - 1, static_cast<int>(std::floor(std::max(x0, x1) + margin)));
  b.y1 = std::min(c.height - 1, static_cast<int>(std::floor(std::max(y0, y1) + margin)));
  return b;
}

// The points the octree finds in the frustum of `box` (one pixel wider than it, against float
// rounding), projected exactly in double on all cores; those the camera clips get a NaN depth. The
// buffers are kept per thread: a tool runs on every mouse move, and fresh pages cost more than the
// projection.
std::span<const Projected> candidates(const Projector& projector, const core::PointCloud& cloud,
                                      const spatial::Octree& tree, const PixelBox& box) {
  thread_local std::vector<std::uint32_t> idsOfThisThread;
  thread_local core::Array<Projected> outOfThisThread;
  // Named here: inside the parallel loop a thread_local would be the worker's own.
  std::vector<std::uint32_t>& ids = idsOfThisThread;
  core::Array<Projected>& out = outOfThisThread;
  tree.frustumQuery(projector.frustumOf(box.x0 - 1.0, box.y0 - 1.0, box.x1 + 2.0, box.y1 + 2.0), ids);
  // In id order the positions are read front to back, which the prefetcher follows; in the
  // octree's order each read of an unordered cloud is a cache miss (5 M points: 0.25 s against
  // 0.03 s for the sort). The answers then come out sorted as well.
  sortIds(ids);
  out.resize(ids.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ids.size(), 1 << 14),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i < r.end(); ++i) {
                        const auto s = projector.project(cloud.positions[ids[i]]);
                        out[i] = {ids[i], s ? *s : ScreenPoint{0, 0, std::numeric_limits<double>::quiet_NaN()}};
                      }
                    });
  return {out.data(), out.size()};
}

// The smallest depth covering each pixel of a window: each point covers the (2r + 1)^2 pixels
// around its own, r = floor(pointSize / 2). Written as one depth per point at its own pixel, then
// a running minimum over 2r + 1 pixels along rows and then columns.
class DepthBuffer {
 public:
  DepthBuffer(const PixelBox& box, double pointSize)
      : m_box(box), m_radius(static_cast<int>(std::floor(std::max(0.0, pointSize) / 2))) {
    m_depth.assign(static_cast<std::size_t>(box.width()) * static_cast<std::size_t>(box.height()),
                   std::numeric_limits<double>::infinity());
  }
  void add(int x, int y, double depth) {
    if (!m_box.contains(x, y)) return;
    double& d = m_depth[index(x, y)];
    d = std::min(d, depth);
  }
  void spread() {
    if (m_radius == 0) return;
    const int w = m_box.width(), h = m_box.height();
    std::vector<double> line(static_cast<std::size_t>(std::max(w, h)));
    auto minimumOver = [&](double* first, int count, std::ptrdiff_t step) {
      for (int i = 0; i < count; ++i) line[static_cast<std::size_t>(i)] = first[i * step];
      for (int i = 0; i < count; ++i) {
        double m = line[static_cast<std::size_t>(i)];
        for (int j = std::max(0, i - m_radius); j <= std::min(count - 1, i + m_radius); ++j) {
          m = std::min(m, line[static_cast<std::size_t>(j)]);
        }
        first[i * step] = m;
      }
    };
    for (int y = 0; y < h; ++y) minimumOver(m_depth.data() + static_cast<std::size_t>(y) * w, w, 1);
    for (int x = 0; x < w; ++x) minimumOver(m_depth.data() + x, h, w);
  }
  [[nodiscard]] double front(int x, int y) const { return m_depth[index(x, y)]; }

 private:
  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y - m_box.y0) * static_cast<std::size_t>(m_box.width()) +
           static_cast<std::size_t>(x - m_box.x0);
  }
  PixelBox m_box;
  int m_radius;
  std::vector<double> m_depth;
};

// The points of `box` for which inside(point) holds, after the visibility and depth filters;
// `camera` is valid.
template <typename Inside>
core::Result<ScreenSelection> selectWhere(const Camera& camera, const core::PointCloud& cloud,
                                          const spatial::Octree& tree, const PixelBox& selectionBox,
                                          const ScreenOptions& o, const Inside& inside) {
  ScreenSelection result;  // the camera was validated by the caller
  if (selectionBox.empty()) return result;
  const Projector projector(camera, cloud);
  // Occluders just outside the selection can still cover its pixels: look as far as a point's half
  // size beyond it.
  const int reach = static_cast<int>(std::ceil(std::max(0.0, o.pointSizePx) / 2)) + 1;
  const PixelBox looked{std::max(0, selectionBox.x0 - reach), std::max(0, selectionBox.y0 - reach),
                        std::min(camera.width - 1, selectionBox.x1 + reach),
                        std::min(camera.height - 1, selectionBox.y1 + reach)};
  const std::span<const Projected> points = candidates(projector, cloud, tree, o.visibleOnly ? looked : selectionBox);
  std::optional<DepthBuffer> depth;
  if (o.visibleOnly) {
    depth.emplace(looked, o.pointSizePx);
    for (const Projected& p : points) {
      if (p.at.depth == p.at.depth)
        depth->add(static_cast<int>(std::floor(p.at.x)), static_cast<int>(std::floor(p.at.y)), p.at.depth);
    }
    depth->spread();
  }
  result.nearestDepth = std::numeric_limits<double>::infinity();
  result.farthestDepth = -std::numeric_limits<double>::infinity();
  for (const Projected& p : points) {
    if (!(p.at.depth == p.at.depth)) continue;  // clipped by the camera
    const int px = static_cast<int>(std::floor(p.at.x)), py = static_cast<int>(std::floor(p.at.y));
    if (!selectionBox.contains(px, py) || !inside(p.at)) continue;
    if (o.depthRange && (p.at.depth < o.depthRange->first || p.at.depth > o.depthRange->second)) continue;
    if (depth && p.at.depth > depth->front(px, py) + o.depthToleranceM) continue;
    result.ids.push_back(p.id);
    result.nearestDepth = std::min(result.nearestDepth, p.at.depth);
    result.farthestDepth = std::max(result.farthestDepth, p.at.depth);
  }
  if (result.ids.empty()) result.nearestDepth = result.farthestDepth = 0;
  return result;  // sorted: the candidates were
}

// The polygon rasterised at pixel centres over `box`: 1 where the centre is inside.
std::vector<std::uint8_t> rasterise(std::span<const Eigen::Vector2d> polygon, const PixelBox& box) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(box.width()) * static_cast<std::size_t>(box.height()), 0);
  std::vector<double> crossings;
  for (int y = box.y0; y <= box.y1; ++y) {
    const double cy = y + 0.5;
    crossings.clear();
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[j];
      if ((a.y() > cy) != (b.y() > cy)) crossings.push_back((b.x() - a.x()) * (cy - a.y()) / (b.y() - a.y()) + a.x());
    }
    std::sort(crossings.begin(), crossings.end());
    // A centre is inside when an odd number of crossings lie to its right (x < crossing).
    std::uint8_t* row = mask.data() + static_cast<std::size_t>(y - box.y0) * static_cast<std::size_t>(box.width());
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      for (int x = box.x0; x <= box.x1; ++x) {
        const double cx = x + 0.5;
        if (cx >= crossings[k] && cx < crossings[k + 1]) row[x - box.x0] = 1;
      }
    }
  }
  return mask;
}

// Squared distance from c to the segment ab.
double squaredDistanceToSegment(const Eigen::Vector2d& c, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((c - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).squaredNorm();
}

// 1 where a pixel centre of `box` lies within `radius` of the path.
std::vector<std::uint8_t> rasteriseStroke(std::span<const Eigen::Vector2d> path, double radius, const PixelBox& box) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(box.width()) * static_cast<std::size_t>(box.height()), 0);
  const double r2 = radius * radius;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector2d& a = path[i];
    const Eigen::Vector2d& b = path[std::min(i + 1, path.size() - 1)];
    // Only the pixels of this segment's own box, grown by the radius.
    const int xa = std::max(box.x0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - radius)));
    const int xb = std::min(box.x1, static_cast<int>(std::floor(std::max(a.x(), b.x()) + radius)));
    const int ya = std::max(box.y0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - radius)));
    const int yb = std::min(box.y1, static_cast<int>(std::floor(std::max(a.y(), b.y()) + radius)));
    for (int y = ya; y <= yb; ++y) {
      for (int x = xa; x <= xb; ++x) {
        if (squaredDistanceToSegment({x + 0.5, y + 0.5}, a, b) <= r2) {
          mask[static_cast<std::size_t>(y - box.y0) * static_cast<std::size_t>(box.width()) +
               static_cast<std::size_t>(x - box.x0)] = 1;
        }
      }
    }
    if (path.size() > 1 && i + 2 == path.size()) break;  // the last vertex ended the last segment
  }
  return mask;
}

// The points of `box` whose pixel is set in `mask`.
core::Result<ScreenSelection> selectMasked(const Camera& camera, const core::PointCloud& cloud,
                                           const spatial::Octree& tree, const PixelBox& box,
                                           const std::vector<std::uint8_t>& mask, const ScreenOptions& options) {
  return selectWhere(camera, cloud, tree, box, options, [&](const ScreenPoint& p) {
    const int px = static_cast<int>(std::floor(p.x)), py = static_cast<int>(std::floor(p.y));
    return mask[static_cast<std::size_t>(py - box.y0) * static_cast<std::size_t>(box.width()) +
                static_cast<std::size_t>(px - box.x0)] != 0;
  });
}

// The pixel box of a set of vertices, grown by `margin`.
PixelBox boundsOf(const Camera& camera, std::span<const Eigen::Vector2d> vertices, double margin) {
  double x0 = vertices[0].x(), x1 = x0, y0 = vertices[0].y(), y1 = y0;
  for (const auto& v : vertices) {
    x0 = std::min(x0, v.x());
    x1 = std::max(x1, v.x());
    y0 = std::min(y0, v.y());
    y1 = std::max(y1, v.y());
  }
  return pixelBox(camera, x0, y0, x1, y1, margin);
}

bool allFinite(std::span<const Eigen::Vector2d> vertices) {
  return std::all_of(vertices.begin(), vertices.end(), [](const Eigen::Vector2d& v) { return v.allFinite(); });
}

}  // namespace

core::Result<ScreenSelection> selectRectangle(const Camera& camera, const core::PointCloud& cloud,
                                              const spatial::Octree& tree, double x0, double y0, double x1, double y1,
                                              const ScreenOptions& options) {
  if (auto s = camera.validate(); !s) return s.error();
  const double left = std::min(x0, x1), right = std::max(x0, x1), top = std::min(y0, y1), bottom = std::max(y0, y1);
  if (!(right > left) || !(bottom > top)) return ScreenSelection{};
  const PixelBox box = pixelBox(camera, left, top, right, bottom, 0);
  return selectWhere(camera, cloud, tree, box, options,
                     [&](const ScreenPoint& p) { return p.x >= left && p.x <= right && p.y >= top && p.y <= bottom; });
}

core::Result<ScreenSelection> selectLasso(const Camera& camera, const core::PointCloud& cloud,
                                          const spatial::Octree& tree, std::span<const Eigen::Vector2d> polygon,
                                          const ScreenOptions& options) {
  if (auto s = camera.validate(); !s) return s.error();
  if (polygon.size() < 3 || !allFinite(polygon)) return ScreenSelection{};
  const PixelBox box = boundsOf(camera, polygon, 0);
  if (box.empty()) return ScreenSelection{};
  return selectMasked(camera, cloud, tree, box, rasterise(polygon, box), options);
}

core::Result<ScreenSelection> selectBrush(const Camera& camera, const core::PointCloud& cloud,
                                          const spatial::Octree& tree, std::span<const Eigen::Vector2d> path,
                                          double radiusPx, const ScreenOptions& options) {
  if (auto s = camera.validate(); !s) return s.error();
  if (path.empty() || !allFinite(path) || !(radiusPx >= 0) || !std::isfinite(radiusPx)) return ScreenSelection{};
  const PixelBox box = boundsOf(camera, path, radiusPx);
  if (box.empty()) return ScreenSelection{};
  return selectMasked(camera, cloud, tree, box, rasteriseStroke(path, radiusPx, box), options);
}

core::Result<std::optional<std::uint32_t>> pickPoint(const Camera& camera, const core::PointCloud& cloud,
                                                     const spatial::Octree& tree, double x, double y,
                                                     double tolerancePx) {
  if (auto s = camera.validate(); !s) return s.error();
  std::optional<std::uint32_t> best;
  if (!std::isfinite(x) || !std::isfinite(y) || !(tolerancePx >= 0)) return best;
  const PixelBox box = pixelBox(camera, x - tolerancePx, y - tolerancePx, x + tolerancePx, y + tolerancePx, 0);
  if (box.empty()) return best;
  const Projector projector(camera, cloud);
  double nearest = std::numeric_limits<double>::infinity();
  for (const Projected& p : candidates(projector, cloud, tree, box)) {
    if (!(p.at.depth == p.at.depth)) continue;
    const double dx = p.at.x - x, dy = p.at.y - y;
    if (dx * dx + dy * dy <= tolerancePx * tolerancePx && p.at.depth < nearest) {
      nearest = p.at.depth;
      best = p.id;
    }
  }
  return best;
}

}  // namespace pcan::selection

#include "selection/screen_spans.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pcan::selection {

namespace {

bool allFinite(std::span<const Eigen::Vector2d> vertices) {
  return std::all_of(vertices.begin(), vertices.end(), [](const Eigen::Vector2d& v) { return v.allFinite(); });
}

// The first pixel whose centre is at or right of `edge` (x + 0.5 >= edge), exactly.
int firstCentreFrom(double edge) {
  constexpr double kFar = 1e9;  // far outside any viewport, and an int
  if (!(std::abs(edge) < kFar)) return edge < 0 ? -static_cast<int>(kFar) : static_cast<int>(kFar);  // NaN: past
  double x = std::ceil(edge - 0.5);
  while (x + 0.5 < edge) ++x;
  while (x - 0.5 >= edge) --x;
  return static_cast<int>(x);
}

// The first pixel whose centre is strictly right of `edge` (x + 0.5 > edge).
int firstCentreAfter(double edge) {
  const int x = firstCentreFrom(edge);
  return x + 0.5 > edge ? x : x + 1;
}

void appendClipped(int y, int x0, int x1, const PixelBox& clip, std::vector<PixelSpan>& out) {
  x0 = std::max(x0, clip.x0);
  x1 = std::min(x1, clip.x1 + 1);
  if (x0 < x1) out.push_back({y, x0, x1});
}

double squaredDistanceToSegment(const Eigen::Vector2d& c, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((c - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).squaredNorm();
}

}  // namespace

PixelBox boundsOf(std::span<const Eigen::Vector2d> vertices, double margin, const PixelBox& clip) {
  if (vertices.empty() || !allFinite(vertices) || !std::isfinite(margin)) return {};
  double x0 = vertices[0].x(), x1 = x0, y0 = vertices[0].y(), y1 = y0;
  for (const auto& v : vertices) {
    x0 = std::min(x0, v.x());
    x1 = std::max(x1, v.x());
    y0 = std::min(y0, v.y());
    y1 = std::max(y1, v.y());
  }
  // The pixels whose centre lies in [x0 - margin, x1 + margin] x [y0 - margin, y1 + margin].
  const PixelBox b{firstCentreFrom(x0 - margin), firstCentreFrom(y0 - margin), firstCentreAfter(x1 + margin) - 1,
                   firstCentreAfter(y1 + margin) - 1};
  return b.intersection(clip);
}

void rectangleSpans(double x0, double y0, double x1, double y1, const PixelBox& clip, std::vector<PixelSpan>& out) {
  const double left = std::min(x0, x1), right = std::max(x0, x1), top = std::min(y0, y1), bottom = std::max(y0, y1);
  if (!(right > left) || !(bottom > top) || !std::isfinite(right - left) || !std::isfinite(bottom - top)) return;
  const int xa = firstCentreFrom(left), xb = firstCentreAfter(right);
  const int ya = std::max(clip.y0, firstCentreFrom(top)), yb = std::min(clip.y1 + 1, firstCentreAfter(bottom));
  for (int y = ya; y < yb; ++y) appendClipped(y, xa, xb, clip, out);
}

void polygonSpans(std::span<const Eigen::Vector2d> polygon, const PixelBox& clip, std::vector<PixelSpan>& out) {
  if (polygon.size() < 3) return;
  const PixelBox box = boundsOf(polygon, 0, clip);
  if (box.empty()) return;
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
    // A centre is inside when an odd number of crossings lie strictly to its right, so between
    // crossings 2k (inclusive) and 2k + 1 (exclusive).
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      appendClipped(y, firstCentreFrom(crossings[k]), firstCentreFrom(crossings[k + 1]), clip, out);
    }
  }
}

void strokeSpans(std::span<const Eigen::Vector2d> path, double radiusPx, const PixelBox& clip,
                 std::vector<PixelSpan>& out) {
  if (!(radiusPx >= 0) || !std::isfinite(radiusPx)) return;
  const PixelBox box = boundsOf(path, radiusPx, clip);
  if (box.empty()) return;
  // Rasterised into a mask of the stroke's box, segment by segment over each one's own box, then
  // read back as runs.
  std::vector<std::uint8_t> mask(box.area(), 0);
  const auto at = [&](int x, int y) -> std::uint8_t& {
    return mask[static_cast<std::size_t>(y - box.y0) * static_cast<std::size_t>(box.width()) +
                static_cast<std::size_t>(x - box.x0)];
  };
  const double r2 = radiusPx * radiusPx;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector2d& a = path[i];
    const Eigen::Vector2d& b = path[std::min(i + 1, path.size() - 1)];
    const std::array<Eigen::Vector2d, 2> ends{a, b};
    const PixelBox segment = boundsOf(ends, radiusPx, box);
    for (int y = segment.y0; y <= segment.y1; ++y) {
      for (int x = segment.x0; x <= segment.x1; ++x) {
        if (squaredDistanceToSegment({x + 0.5, y + 0.5}, a, b) <= r2) at(x, y) = 1;
      }
    }
    if (path.size() > 1 && i + 2 == path.size()) break;  // the last vertex ended the last segment
  }
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1;) {
      if (!at(x, y)) {
        ++x;
        continue;
      }
      const int start = x;
      while (x <= box.x1 && at(x, y)) ++x;
      out.push_back({y, start, x});
    }
  }
}

}  // namespace pcan::selection

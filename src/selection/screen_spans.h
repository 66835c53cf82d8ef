#pragma once
// The screen tools' shapes as pixels: a rectangle, a free-form polygon or a brush stroke turned
// into runs of pixels per row (spans), the form ScreenIndex (screen_index.h) reads its bins in.
// A pixel belongs to a shape when its centre (x + 0.5, y + 0.5) does: inside the rectangle,
// inside the polygon by the even-odd rule (so a self-crossing lasso is well defined), or within
// the brush's radius of its path.

#include <Eigen/Core>
#include <span>
#include <vector>

namespace pcan::selection {

// A window of whole pixels, both corners inclusive.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  [[nodiscard]] bool empty() const { return x1 < x0 || y1 < y0; }
  [[nodiscard]] int width() const { return x1 - x0 + 1; }
  [[nodiscard]] int height() const { return y1 - y0 + 1; }
  [[nodiscard]] std::size_t area() const {
    return empty() ? 0 : static_cast<std::size_t>(width()) * static_cast<std::size_t>(height());
  }
  [[nodiscard]] bool contains(int x, int y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
  [[nodiscard]] PixelBox grown(int by) const { return {x0 - by, y0 - by, x1 + by, y1 + by}; }
  [[nodiscard]] PixelBox intersection(const PixelBox& o) const {
    return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
  }
};

// Pixels x0 <= x < x1 of row y.
struct PixelSpan {
  int y, x0, x1;
};

// The smallest box holding the pixels whose centre lies within `margin` of the vertices' bounding
// box; empty when there are no vertices or one is not finite. Clipped to `clip`.
[[nodiscard]] PixelBox boundsOf(std::span<const Eigen::Vector2d> vertices, double margin, const PixelBox& clip);

// Each function appends the shape's spans within `clip`, row by row, in increasing x.
// [left, right] x [top, bottom] (either order); empty when it has no area or is not finite.
void rectangleSpans(double x0, double y0, double x1, double y1, const PixelBox& clip, std::vector<PixelSpan>& out);
// Fewer than 3 vertices, or a vertex not finite, give no spans.
void polygonSpans(std::span<const Eigen::Vector2d> polygon, const PixelBox& clip, std::vector<PixelSpan>& out);
// A path of at least one vertex (one vertex: a round brush) and a radius >= 0.
void strokeSpans(std::span<const Eigen::Vector2d> path, double radiusPx, const PixelBox& clip,
                 std::vector<PixelSpan>& out);

}  // namespace pcan::selection

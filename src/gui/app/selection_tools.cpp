#include "gui/app/selection_tools.h"

#include <memory>

#include "selection/pixel_selection.h"
#include "selection/screen_selection.h"
#include "spatial/octree.h"

namespace pcan::gui {

selection::CombineMode combineModeFor(Qt::KeyboardModifiers modifiers) {
  const bool shift = modifiers & Qt::ShiftModifier, alt = modifiers & Qt::AltModifier;
  if (shift && alt) return selection::CombineMode::Intersect;
  if (alt) return selection::CombineMode::Subtract;
  if (shift) return selection::CombineMode::Add;
  return selection::CombineMode::Replace;
}

namespace {

core::Result<std::shared_ptr<const spatial::Octree>> octreeOf(document::Document& doc) {
  auto tree = doc.indexes().octree();
  if (!tree) return core::makeError(core::ErrorCode::IoFailure, "the octree could not be built");
  return tree;
}

// The tool's answer met with the selection; how many points and pixels it held.
core::Result<std::size_t> metWith(document::Document& doc, document::TemporarySelection answer,
                                  selection::CombineMode mode) {
  const std::size_t count = answer.points.size() + answer.pixels.size();
  doc.select(answer, mode);
  return count;
}

}  // namespace

PixelRectangle rectangleEdges(QPointF corner, QPointF opposite) {
  const QRect r = QRect(corner.toPoint(), opposite.toPoint()).normalized();
  return {static_cast<double>(r.left()), static_cast<double>(r.top()), r.right() + 1.0, r.bottom() + 1.0};
}

void drawShape(document::ScreenDrag& drag, SelectionTool tool, const std::vector<QPointF>& shape, double brushRadiusPx) {
  if (shape.empty()) return;
  if (tool == SelectionTool::Rectangle) {
    if (shape.size() < 2) return;
    const PixelRectangle r = rectangleEdges(shape.front(), shape.back());
    drag.rectangle(r.x0, r.y0, r.x1, r.y1);
    return;
  }
  std::vector<Eigen::Vector2d> points;
  points.reserve(shape.size());
  for (const QPointF& p : shape) points.emplace_back(p.x(), p.y());
  if (tool == SelectionTool::Lasso) {
    drag.lasso(points);
  } else {
    drag.brush(points, brushRadiusPx);
  }
}

std::optional<std::uint32_t> pickedPoint(document::Document& doc, const selection::Camera& camera, QPoint at,
                                         const selection::ViewOptions& drawn) {
  const auto tree = octreeOf(doc);
  if (!tree) return std::nullopt;
  auto p = selection::pickPoint(camera, doc.dataset().cloud, *tree.value(), at.x() + 0.5, at.y() + 0.5, 4, drawn);
  return p ? p.value() : std::nullopt;
}

core::Result<std::size_t> selectPointAt(document::Document& doc, const selection::Camera& camera, QPoint at,
                                        const selection::ViewOptions& drawn, selection::CombineMode mode) {
  document::TemporarySelection answer;
  if (const auto p = pickedPoint(doc, camera, at, drawn)) answer.points.push_back(*p);
  return metWith(doc, std::move(answer), mode);
}

core::Result<std::size_t> selectPixel(document::Document& doc, std::size_t map, std::uint32_t mapPixel,
                                      selection::CombineMode mode) {
  const core::Dataset& d = doc.dataset();
  if (map >= d.maps.size()) return core::makeError(core::ErrorCode::InvalidArgument, "no such panoramic map");
  const std::uint32_t cols = d.maps[map].cols;
  auto p = selection::pixelSelection(d, map, mapPixel / cols, mapPixel % cols);
  if (!p) return p.error();
  document::TemporarySelection answer;
  answer.points = std::move(p.value().points);
  for (std::uint32_t pixel : p.value().invalidPixels) answer.pixels.push_back({static_cast<std::uint16_t>(map), pixel});
  return metWith(doc, std::move(answer), mode);
}

}  // namespace pcan::gui

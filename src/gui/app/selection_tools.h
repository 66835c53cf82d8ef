#pragma once
// From a click or a drag in a view to the document's temporary selection (issue 15): the
// selection module's tool over the document's indexes, then Document::select with the mode the
// keys held give. Nothing is decided here that the command line's `pcannotate select` does not
// decide the same way (`pcannotate select frustum --through`, `select lasso`, `select brush`, `select
// point`, `select pixel`).

#include <QPoint>
#include <QRect>
#include <Qt>

#include <QPointF>
#include <vector>

#include "document/document.h"
#include "document/screen_drag.h"
#include "gui/app/session.h"
#include "selection/camera.h"

namespace pcan::gui {

// No key: replace; Shift: add; Alt: take away; Shift+Alt: keep what both hold. (Ctrl is the
// camera's, as in the thesis.)
[[nodiscard]] selection::CombineMode combineModeFor(Qt::KeyboardModifiers modifiers);

// Each returns an error from the tool (the document is unchanged then), or how many points and
// pixels the tool's answer held.
// The visible point nearest the camera within a few pixels of `at`, of those the view draws
// (PointView::drawnOptions; none: an empty answer).
[[nodiscard]] core::Result<std::size_t> selectPointAt(document::Document& doc, const selection::Camera& camera, QPoint at,
                                                      const selection::ViewOptions& drawn, selection::CombineMode mode);
// The pixels a dragged rectangle covers, as edges (screen_spans.h): from one corner's pixel to
// the other's, both included.
struct PixelRectangle {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
[[nodiscard]] PixelRectangle rectangleEdges(QPointF corner, QPointF opposite);

// The shape a tool drew on the 3D view (PointView::shapeDrawn), asked of `drag`: the rectangle
// covers the pixels from one corner's to the other's, both included; the lasso is a polygon; the
// brush a path with its radius.
void drawShape(document::ScreenDrag& drag, SelectionTool tool, const std::vector<QPointF>& shape, double brushRadiusPx);
// The point pickPoint finds at `at` (the pixel's centre) of those drawn, none when there is none
// or it fails.
[[nodiscard]] std::optional<std::uint32_t> pickedPoint(document::Document& doc, const selection::Camera& camera, QPoint at,
                                                       const selection::ViewOptions& drawn);
// Map `map`'s pixel (row * cols + col): its point, or the pixel itself when it is invalid.
[[nodiscard]] core::Result<std::size_t> selectPixel(document::Document& doc, std::size_t map, std::uint32_t mapPixel,
                                                    selection::CombineMode mode);

}  // namespace pcan::gui

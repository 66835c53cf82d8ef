#pragma once
// From a click or a drag in a view to the document's temporary selection (issue 15): the
// selection module's tool over the document's indexes, then Document::select with the mode the
// keys held give. Nothing is decided here that the command line's `pcannotate select` does not
// decide the same way (`pcannotate select frustum --through`, `select point`, `select pixel`).

#include <QPoint>
#include <QRect>
#include <Qt>

#include "document/document.h"
#include "selection/camera.h"

namespace pcan::gui {

// No key: replace; Shift: add; Alt: take away; Shift+Alt: keep what both hold. (Ctrl is the
// camera's, as in the thesis.)
[[nodiscard]] selection::CombineMode combineModeFor(Qt::KeyboardModifiers modifiers);

// Each returns an error from the tool (the document is unchanged then), or how many points and
// pixels the tool's answer held.
// The points whose projection lies in `rectangle` (logical pixels of `camera`'s view), at every
// depth: the thesis's frustum.
[[nodiscard]] core::Result<std::size_t> selectRectangle(document::Document& doc, const selection::Camera& camera,
                                                        QRect rectangle, double pointSizePx,
                                                        selection::CombineMode mode);
// The visible point nearest the camera within a few pixels of `at` (none: an empty answer).
[[nodiscard]] core::Result<std::size_t> selectPointAt(document::Document& doc, const selection::Camera& camera, QPoint at,
                                                      selection::CombineMode mode);
// Map `map`'s pixel (row * cols + col): its point, or the pixel itself when it is invalid.
[[nodiscard]] core::Result<std::size_t> selectPixel(document::Document& doc, std::size_t map, std::uint32_t mapPixel,
                                                    selection::CombineMode mode);

}  // namespace pcan::gui

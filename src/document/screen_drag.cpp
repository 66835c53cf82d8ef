#include "document/screen_drag.h"

namespace pcan::document {

core::Result<ScreenDrag> ScreenDrag::start(Document& doc, const selection::Camera& camera,
                                           const selection::ViewOptions& options, selection::CombineMode mode) {
  auto index = doc.indexes().screenIndex(camera, options);
  if (!index) return index.error();
  return ScreenDrag(doc, std::move(index).value(), mode);
}

void ScreenDrag::rectangle(double x0, double y0, double x1, double y1, const selection::DepthRange& depth) {
  show(m_index->rectangle(x0, y0, x1, y1, depth));
}

void ScreenDrag::lasso(std::span<const Eigen::Vector2d> polygon) { show(m_index->lasso(polygon)); }

void ScreenDrag::brush(std::span<const Eigen::Vector2d> path, double radiusPx) {
  show(m_index->brush(path, radiusPx));
}

void ScreenDrag::show(selection::ScreenSelection answer) {
  if (answer.ids == m_answer.ids && !m_answer.ids.empty()) return;  // nothing to redraw
  m_answer = std::move(answer);
  TemporarySelection shape{m_answer.ids, {}};
  if (m_mode == selection::CombineMode::Replace) {
    m_doc->select(shape, selection::CombineMode::Replace);
  } else {
    m_doc->select(combine(m_base, shape, m_mode), selection::CombineMode::Replace);
  }
}

}  // namespace pcan::document

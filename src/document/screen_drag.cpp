#include "document/screen_drag.h"

#include "selection/screen_selection.h"

namespace pcan::document {

core::Result<ScreenDrag> ScreenDrag::start(Document& doc, const selection::Camera& camera,
                                           const selection::ViewOptions& options, selection::CombineMode mode) {
  if (auto s = camera.validate(); !s) return s.error();
  std::shared_ptr<const spatial::Octree> octree = doc.indexes().octree();
  if (!octree) return core::makeError(core::ErrorCode::IoFailure, "the octree could not be built");
  ScreenDrag drag(doc, camera, options, std::move(octree), mode);
  if (options.visibleOnly) {  // every shape asks the view's index: built now, at the press
    auto index = doc.indexes().screenIndex(camera, options);
    if (!index) return index.error();
    drag.m_index = std::move(index).value();
  }
  return drag;
}

const selection::ScreenIndex* ScreenDrag::index() {
  if (!m_index) {
    auto index = m_doc->indexes().screenIndex(m_camera, m_options);
    if (!index) return nullptr;
    m_index = std::move(index).value();
  }
  return m_index.get();
}

void ScreenDrag::rectangle(double x0, double y0, double x1, double y1, const selection::DepthRange& depth) {
  if (m_options.visibleOnly) {
    m_index->rectangle(x0, y0, x1, y1, depth, m_next);
    return show();
  }
  selection::ScreenOptions options;
  static_cast<selection::ViewOptions&>(options) = m_options;
  options.depthRange = depth;
  if (selection::selectRectangle(m_camera, m_doc->dataset().cloud, *m_octree, x0, y0, x1, y1, options,
                                 m_candidates, m_next)) {
    show();  // the camera was validated at the press
  }
}

void ScreenDrag::lasso(std::span<const Eigen::Vector2d> polygon) {
  if (const selection::ScreenIndex* i = index()) {
    i->lasso(polygon, {}, m_next);
    show();
  }
}

void ScreenDrag::brush(std::span<const Eigen::Vector2d> path, double radiusPx) {
  if (const selection::ScreenIndex* i = index()) {
    i->brush(path, radiusPx, {}, m_next);
    show();
  }
}

void ScreenDrag::show() {
  if (m_next.ids == m_answer.ids && !m_answer.ids.empty()) return;  // nothing to redraw
  std::swap(m_answer, m_next);  // the last answer's memory takes the next one
  if (m_mode == selection::CombineMode::Replace) {
    m_doc->replaceSelection(m_answer.ids);
  } else {
    m_doc->select(combine(m_base, TemporarySelection{m_answer.ids, {}}, m_mode), selection::CombineMode::Replace);
  }
}

}  // namespace pcan::document

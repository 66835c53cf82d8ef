#pragma once
// ScreenDrag: a rectangle, lasso or brush stroke drawn on a view of the cloud, the selection
// following every mouse move (issue 15). At the press the camera's screen index comes from the
// document's cache (built then if the camera moved since the last one); each move asks it (a few
// milliseconds at millions of points) and meets the answer with the selection as it was at the
// press, so a shape that shrinks again gives points back. The window, the latency benchmark and
// the annotation benchmark drive the same object.
//
// A rectangle through every depth (the thesis's frustum) builds no index of the view: each move
// asks the octree for the rectangle's frustum and projects only those points (screen_selection.h's
// one-shot rectangle, the same answer). An index of every point in view was 4.6 bytes a point of
// an overview of 100 M points, beside the visible one the other tools keep (issue 16).
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <span>

#include "core/error.h"
#include "document/document.h"
#include "selection/camera.h"
#include "selection/screen_index.h"

namespace pcan::document {

class ScreenDrag {
 public:
  // `options.visibleOnly`: what the camera shows only (lasso and brush by default), or every depth
  // (the rectangle: the thesis's frustum).
  [[nodiscard]] static core::Result<ScreenDrag> start(Document& doc, const selection::Camera& camera,
                                                      const selection::ViewOptions& options,
                                                      selection::CombineMode mode);
  // The shape so far, in pixels of the camera (the conventions of selection/screen_spans.h).
  // The rectangle's points between `depth`'s two distances only (the thesis's frustum depth).
  void rectangle(double x0, double y0, double x1, double y1, const selection::DepthRange& depth = {});
  void lasso(std::span<const Eigen::Vector2d> polygon);
  void brush(std::span<const Eigen::Vector2d> path, double radiusPx);
  // The shape's last answer: its points, nearest and farthest (the frustum's depths).
  [[nodiscard]] const selection::ScreenSelection& answer() const { return m_answer; }

 private:
  ScreenDrag(Document& doc, const selection::Camera& camera, const selection::ViewOptions& options,
             std::shared_ptr<const spatial::Octree> octree, selection::CombineMode mode)
      : m_doc(&doc), m_camera(camera), m_options(options), m_octree(std::move(octree)), m_mode(mode),
        m_base(doc.selection()) {}
  // The cache's index of the view (built at the first lasso or brush move of a through drag).
  [[nodiscard]] const selection::ScreenIndex* index();
  // m_next, the shape's new answer, shown unless it is the last one.
  void show();
  Document* m_doc;
  selection::Camera m_camera;
  selection::ViewOptions m_options;
  std::shared_ptr<const spatial::Octree> m_octree;
  std::shared_ptr<const selection::ScreenIndex> m_index;
  std::vector<std::uint32_t> m_candidates;  // a through rectangle's, from the octree
  selection::CombineMode m_mode;
  TemporarySelection m_base;
  selection::ScreenSelection m_answer, m_next;
};

}  // namespace pcan::document

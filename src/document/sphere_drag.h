#pragma once
// SphereDrag: the thesis's selection sphere (5.5.2; issue 15), placed on a point, moved in the
// view plane or along the view axis, its radius changed, the selection following each step: the
// points inside met with the selection as it was when the sphere was placed. The window, the
// latency benchmark and the annotation benchmark drive the same object.
#include <Eigen/Core>
#include <cstddef>
#include <limits>

#include "document/document.h"
#include "selection/screen_index.h"

namespace pcan::document {

class SphereDrag {
 public:
  // The points `drawn` does not draw (selection::ViewOptions::drawn) are left out.
  SphereDrag(Document& doc, const Eigen::Vector3d& centre, double radiusM, selection::CombineMode mode,
             selection::ViewOptions drawn = {});
  void moveTo(const Eigen::Vector3d& centre);  // global frame
  void setRadius(double radiusM);
  [[nodiscard]] const Eigen::Vector3d& centre() const { return m_centre; }
  [[nodiscard]] double radius() const { return m_radius; }
  [[nodiscard]] std::size_t inside() const { return m_inside; }  // points in the sphere, last step

 private:
  void update();
  Document* m_doc;
  Eigen::Vector3d m_centre;
  double m_radius;
  selection::CombineMode m_mode;
  selection::ViewOptions m_drawn;
  TemporarySelection m_base;
  std::size_t m_inside = 0;
};

}  // namespace pcan::document

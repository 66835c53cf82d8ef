#pragma once
// SphereDrag: the thesis's selection sphere (5.5.2; issue 15), placed on a point, moved in the
// view plane or along the view axis, its radius changed, the selection following each step: the
// points inside met with the selection as it was when the sphere was placed. The window, the
// latency benchmark and the annotation benchmark drive the same object.
#include <Eigen/Core>
#include <cstddef>
#include <limits>

#include "document/document.h"

namespace pcan::document {

class SphereDrag {
 public:
  // `cutAboveZ` (the cloud's local frame): points the view does not draw, left out.
  SphereDrag(Document& doc, const Eigen::Vector3d& centre, double radiusM, selection::CombineMode mode,
             double cutAboveZ = std::numeric_limits<double>::infinity());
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
  double m_cutAboveZ;
  TemporarySelection m_base;
  std::size_t m_inside = 0;
};

}  // namespace pcan::document

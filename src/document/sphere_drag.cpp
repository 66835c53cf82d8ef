#include "document/sphere_drag.h"

#include <algorithm>
#include <cmath>

#include "selection/shape_selection.h"

namespace pcan::document {

SphereDrag::SphereDrag(Document& doc, const Eigen::Vector3d& centre, double radiusM, selection::CombineMode mode,
                       selection::ViewOptions drawn)
    : m_doc(&doc), m_centre(centre), m_radius(std::max(0.0, radiusM)), m_mode(mode), m_drawn(std::move(drawn)),
      m_base(doc.selection()) {
  update();
}

void SphereDrag::moveTo(const Eigen::Vector3d& centre) {
  m_centre = centre;
  update();
}

void SphereDrag::setRadius(double radiusM) {
  m_radius = std::isfinite(radiusM) ? std::max(0.0, radiusM) : m_radius;
  update();
}

void SphereDrag::update() {
  const auto tree = m_doc->indexes().octree();
  if (!tree) return;
  const core::PointCloud& cloud = m_doc->dataset().cloud;
  TemporarySelection inside{selection::selectSphere(*tree, cloud, m_centre, m_radius), {}};
  std::erase_if(inside.points, [&](std::uint32_t p) { return !m_drawn.drawn(cloud, p); });
  m_inside = inside.points.size();
  m_doc->select(m_mode == selection::CombineMode::Replace ? inside : combine(m_base, inside, m_mode),
                selection::CombineMode::Replace);
}

}  // namespace pcan::document

#include "gui/viewer3d/prepared_cloud.h"

namespace pcan::gui {

ColourMode firstColourMode(const core::PointCloud& cloud) {
  return available(ColourMode::Own, cloud) ? ColourMode::Own : ColourMode::Height;
}

PreparedCloud prepareCloud(const core::PointCloud& cloud, const annotation::Annotation& annotation, ColourMode mode) {
  PreparedCloud p;
  p.order = LevelOfDetailOrder(static_cast<std::uint32_t>(cloud.pointCount()));
  p.mode = mode;
  p.positions = p.order.permuted<core::Vec3f>(cloud.positions);
  p.colours = p.order.permuted<core::Rgb8>(pointColours(cloud, mode, &p.ramp));
  p.groups = p.order.permuted<std::uint32_t>(annotation.pointGroups());
  p.selected.assign(p.order.size(), 0);
  return p;
}

}  // namespace pcan::gui

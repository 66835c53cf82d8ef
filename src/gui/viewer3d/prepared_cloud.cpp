#include "gui/viewer3d/prepared_cloud.h"

namespace pcan::gui {

ColourMode firstColourMode(const core::PointCloud& cloud) {
  return available(ColourMode::Own, cloud) ? ColourMode::Own : ColourMode::Height;
}

PreparedCloud prepareCloud(const core::PointCloud& cloud, std::shared_ptr<const spatial::Octree> octree,
                           ColourMode mode) {
  PreparedCloud p;
  p.order = std::make_shared<const DrawOrder>(std::move(octree));
  p.mode = mode;
  p.positions = p.order->permuted(std::span<const core::Vec3f>(cloud.positions.data(), cloud.positions.size()));
  const std::vector<core::Rgb8> colours = pointColours(cloud, mode, &p.ramp);
  p.colours = p.order->permuted(std::span<const core::Rgb8>(colours));
  p.selected.assign(p.order->size(), 0);
  return p;
}

}  // namespace pcan::gui

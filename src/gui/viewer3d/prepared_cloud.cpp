#include "gui/viewer3d/prepared_cloud.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace pcan::gui {

ColourMode firstColourMode(const core::PointCloud& cloud) {
  return available(ColourMode::Own, cloud) ? ColourMode::Own : ColourMode::Height;
}

PreparedCloud prepareCloud(const core::PointCloud& cloud, std::shared_ptr<const spatial::Octree> octree,
                           ColourMode mode) {
  PreparedCloud p;
  p.order = std::make_shared<const DrawOrder>(std::move(octree));
  p.mode = mode;
  // A chunk at a time, so that no float copy of the whole cloud exists beside the cloud. The
  // counts in one array (its own mapping, whose pages go back to the system as chunks go up: small
  // arrays, one a chunk, would be freed into the workers' malloc arenas and stay there).
  const std::uint32_t n = p.order->size();
  p.positions.resize((std::size_t{n} + kChunkPoints - 1) / kChunkPoints);
  p.counts.resize(std::size_t{n} * 3);
  const std::span<const core::Vec3f> local(cloud.positions.data(), cloud.positions.size());
  tbb::parallel_for(std::size_t{0}, p.positions.size(), [&](std::size_t k) {
    const auto first = static_cast<std::uint32_t>(k * kChunkPoints);
    const std::uint32_t count = std::min(n - first, kChunkPoints);
    core::Array<core::Vec3f> slots;
    slots.resize(count);
    p.order->gather(local, first, count, slots.data());
    p.positions[k] = chunkPositions(std::span<const core::Vec3f>(slots.data(), count),
                                    std::span<std::uint16_t>(p.counts.data() + std::size_t{first} * 3, std::size_t{count} * 3));
  });
  const std::vector<core::Rgb8> colours = pointColours(cloud, mode, &p.ramp);
  p.colours = p.order->permuted(std::span<const core::Rgb8>(colours));
  return p;
}

}  // namespace pcan::gui

#include "gui/viewer3d/chunk_positions.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcan::gui {

Eigen::Vector3f ChunkPositions::at(std::size_t i) const {
  if (!quantised()) return {floats[i].x, floats[i].y, floats[i].z};
  const std::uint16_t* c = &counts[3 * i];
  return origin + step.cwiseProduct(Eigen::Vector3f(c[0], c[1], c[2]));
}

ChunkPositions chunkPositions(std::span<const core::Vec3f> positions, std::span<std::uint16_t> counts, float maxStepM) {
  constexpr float kCounts = std::numeric_limits<std::uint16_t>::max();
  ChunkPositions chunk;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const core::Vec3f& p : positions) {
    const Eigen::Vector3f v(p.x, p.y, p.z);
    lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3f step = (hi - lo) / kCounts;
  if (positions.empty() || !(step.maxCoeff() <= maxStepM)) {
    chunk.floats.assign(positions.begin(), positions.end());
    return chunk;
  }
  chunk.origin = lo;
  // A flat box (every point at one height) has a zero step on that axis: any other does.
  chunk.step = step.unaryExpr([](float s) { return s > 0 ? s : 1.0f; });
  const Eigen::Vector3f perMetre = chunk.step.cwiseInverse();
  std::uint16_t* out = counts.data();
  for (const core::Vec3f& p : positions) {
    const Eigen::Vector3f c = (Eigen::Vector3f(p.x, p.y, p.z) - lo).cwiseProduct(perMetre);
    for (int axis = 0; axis < 3; ++axis) {
      *out++ = static_cast<std::uint16_t>(std::clamp(std::lround(c[axis]), 0L, static_cast<long>(kCounts)));
    }
  }
  chunk.counts = counts.first(positions.size() * 3);
  return chunk;
}

}  // namespace pcan::gui

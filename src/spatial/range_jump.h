#pragma once
// The depth-jump test of scan grids, shared by the grid normal estimation (grid_normals.cpp: which
// pixels measure a surface's spacing) and region growing (selection/region_hierarchy.cpp: which
// neighbour pixels may join). Two neighbouring samples of one scan lie on different surfaces when
// their distance is at least kRangeJumpRatio times the spacing their beams would have on a surface
// facing the scanner; a surface seen up to acos(1 / 20) = 87 degrees off its normal stays one.
//
// Example: beams 0.01 rad apart, the nearer sample 2 m away: facing spacing 0.02 m, so samples
// 0.4 m apart or more are a jump, as from a table top's edge (0.74 m up) to the floor seen past it.

#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace pcan::spatial {

inline constexpr float kRangeJumpRatio = 20.0f;

// Distance and facing spacing in one unit (metres); NaN counts as a jump.
[[nodiscard]] inline bool isRangeJump(float distance, float facingSpacing) {
  return !(distance < kRangeJumpRatio * facingSpacing);
}

// A sample of one scan seen from its scanner: its beam's unit direction and its range (metres).
struct BeamSample {
  core::Vec3f direction;
  float range;
};

// From a sample's offset from its scanner; a sample at the scanner itself gives NaN (a jump).
[[nodiscard]] inline BeamSample beamSample(const core::Vec3f& offset) {
  const float range = std::sqrt(offset.x * offset.x + offset.y * offset.y + offset.z * offset.z);
  return {{offset.x / range, offset.y / range, offset.z / range}, range};
}

// The test for two samples of one scan: the facing spacing is the nearer one's range times the
// angle between their beams (as its chord on the unit sphere: the same for neighbouring beams).
// Squared, so that it takes no square root: region growing asks it of every neighbour pair.
[[nodiscard]] inline bool isRangeJump(const BeamSample& a, const BeamSample& b) {
  const float cx = a.direction.x - b.direction.x, cy = a.direction.y - b.direction.y,
              cz = a.direction.z - b.direction.z;
  const float dx = a.range * a.direction.x - b.range * b.direction.x,
              dy = a.range * a.direction.y - b.range * b.direction.y,
              dz = a.range * a.direction.z - b.range * b.direction.z;
  const float nearer = std::min(a.range, b.range);
  return !(dx * dx + dy * dy + dz * dz <
           kRangeJumpRatio * kRangeJumpRatio * nearer * nearer * (cx * cx + cy * cy + cz * cz));
}

}  // namespace pcan::spatial

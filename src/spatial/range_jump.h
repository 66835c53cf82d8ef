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

// Two samples of one scan as offsets from its scanner (metres): the facing spacing is the nearer
// one's range times the angle between their beams (as its chord on the unit sphere, the same for
// neighbouring beams). A sample at the scanner itself counts as a jump.
[[nodiscard]] inline bool isRangeJump(const core::Vec3f& a, const core::Vec3f& b) {
  const float ra = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z), rb = std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
  const float cx = a.x / ra - b.x / rb, cy = a.y / ra - b.y / rb, cz = a.z / ra - b.z / rb;
  const float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return isRangeJump(std::sqrt(dx * dx + dy * dy + dz * dz), std::min(ra, rb) * std::sqrt(cx * cx + cy * cy + cz * cz));
}

}  // namespace pcan::spatial

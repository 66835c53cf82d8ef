#include "spatial/range_jump.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pcan::spatial {
namespace {

// A sample `range` metres along the beam `elevationRad` above the x axis, in the x-z plane.
BeamSample along(float elevationRad, float range) {
  return beamSample({range * std::cos(elevationRad), 0.0f, range * std::sin(elevationRad)});
}

TEST(RangeJump, SplitsSamplesTwentyFacingSpacingsApart) {
  // Beams 0.01 rad apart, the nearer sample 2 m away: facing spacing 0.02 m, a jump from 0.4 m.
  EXPECT_FALSE(isRangeJump(0.39f, 0.02f));
  EXPECT_TRUE(isRangeJump(0.41f, 0.02f));
  EXPECT_FALSE(isRangeJump(along(0.0f, 2.0f), along(0.01f, 2.0f)));  // facing the scanner
  EXPECT_FALSE(isRangeJump(along(0.0f, 2.0f), along(0.01f, 2.3f)));  // 0.3 m apart
  EXPECT_TRUE(isRangeJump(along(0.0f, 2.0f), along(0.01f, 2.5f)));   // 0.5 m apart
  EXPECT_TRUE(isRangeJump(along(0.01f, 2.5f), along(0.0f, 2.0f)));   // either order
}

TEST(RangeJump, KeepsASurfaceSeenUpTo87DegreesOffItsNormalAsOne) {
  // A plane 1 m below the scanner sampled by beams 0.01 rad apart: the range grows with the
  // beam's incidence angle, up to 1 / cos(incidence) facing spacings between neighbours.
  const auto onFloor = [](float depressionRad) { return along(-depressionRad, 1.0f / std::sin(depressionRad)); };
  for (float incidenceDeg : {0.0f, 45.0f, 80.0f, 86.0f}) {
    const float depression = (90.0f - incidenceDeg) * std::numbers::pi_v<float> / 180.0f;
    EXPECT_FALSE(isRangeJump(onFloor(depression), onFloor(depression - 0.01f))) << incidenceDeg;
  }
  const float grazing = 1.5f * std::numbers::pi_v<float> / 180.0f;  // 88.5 degrees: beyond the ratio
  EXPECT_TRUE(isRangeJump(onFloor(grazing), onFloor(grazing - 0.01f)));
}

TEST(RangeJump, CountsASampleAtTheScannerAsAJump) {
  EXPECT_TRUE(isRangeJump(beamSample({0, 0, 0}), along(0.0f, 1.0f)));
}

}  // namespace
}  // namespace pcan::spatial

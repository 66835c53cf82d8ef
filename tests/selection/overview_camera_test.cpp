// The first view of a cloud: an indoor scan seen from above with its ceiling cut away, every point
// below the cut inside the picture and the picture well filled; clouds without scanners, and a
// single point, get a valid view too.
#include "selection/overview_camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "selection/simulated_room.h"

namespace pcan::selection {
namespace {

struct Framing {
  std::size_t inView = 0, outside = 0;
  double xLo = 1e9, xHi = -1e9, yLo = 1e9, yHi = -1e9;
};

Framing frame(const Camera& camera, const core::PointCloud& cloud, double maxZ) {
  const Projector projector(camera, cloud);
  Framing f;
  for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
    if (cloud.globalPosition(i).z() > maxZ) continue;
    const auto s = projector.project(cloud.positions[i]);
    if (!s || s->x < 0 || s->x >= camera.width || s->y < 0 || s->y >= camera.height) {
      ++f.outside;
      continue;
    }
    ++f.inView;
    f.xLo = std::min(f.xLo, s->x), f.xHi = std::max(f.xHi, s->x), f.yLo = std::min(f.yLo, s->y), f.yHi = std::max(f.yHi, s->y);
  }
  return f;
}

TEST(OverviewCamera, AnIndoorScanLosesItsCeilingAndFillsThePicture) {
  const test::SimulatedRoom room(2, 120, 240, false);
  const Overview o = overviewCamera(room.dataset, 960, 600);
  ASSERT_TRUE(o.camera.validate().ok());
  ASSERT_TRUE(o.maxZ);
  // The truth: every ceiling point is cut, every floor and table point kept.
  std::size_t ceilingKept = 0, floorCut = 0, tableCut = 0;
  for (std::size_t i = 0; i < room.dataset.cloud.pointCount(); ++i) {
    const double z = room.dataset.cloud.globalPosition(i).z();
    ceilingKept += room.classOfPoint[i] == "ceiling" && z <= *o.maxZ;
    floorCut += room.classOfPoint[i] == "floor" && z > *o.maxZ;
    tableCut += room.classOfPoint[i] == "table" && z > *o.maxZ;
  }
  EXPECT_EQ(ceilingKept, 0u);
  EXPECT_EQ(floorCut, 0u);
  EXPECT_EQ(tableCut, 0u);
  const Framing f = frame(o.camera, room.dataset.cloud, *o.maxZ);
  EXPECT_EQ(f.outside, 0u);
  EXPECT_GT(std::max((f.xHi - f.xLo) / 960, (f.yHi - f.yLo) / 600), 0.85);
}

TEST(OverviewCamera, ARoomWithoutScannersLosesItsCeilingTooButOpenGroundIsShownWhole) {
  test::SimulatedRoom room(2, 120, 240, false);
  room.dataset.maps.clear();  // as a PLY: no scanner positions
  const Overview o = overviewCamera(room.dataset, 400, 300);
  ASSERT_TRUE(o.maxZ) << "a ceiling over a floor: a room";
  std::size_t ceilingKept = 0, floorCut = 0;
  for (std::size_t i = 0; i < room.dataset.cloud.pointCount(); ++i) {
    const double z = room.dataset.cloud.globalPosition(i).z();
    ceilingKept += room.classOfPoint[i] == "ceiling" && z <= *o.maxZ;
    floorCut += room.classOfPoint[i] == "floor" && z > *o.maxZ;
  }
  EXPECT_EQ(ceilingKept, 0u);
  EXPECT_EQ(floorCut, 0u);

  // Open ground, 50 x 50 m, with a few trees 8 m tall: the crowns cover little of it.
  core::Dataset ground;
  for (int x = 0; x < 500; ++x) {
    for (int y = 0; y < 500; ++y) ground.cloud.positions.push_back({static_cast<float>(x) * 0.1f, static_cast<float>(y) * 0.1f, 0.02f * static_cast<float>((x * 7 + y * 3) % 5)});
  }
  for (int t = 0; t < 12; ++t) {
    for (int k = 0; k < 2000; ++k) {
      const float a = static_cast<float>(k) * 0.37f, r = 1.5f * static_cast<float>(k % 10) / 10;
      ground.cloud.positions.push_back({4.0f * static_cast<float>(t) + r * std::cos(a), 20 + r * std::sin(a), 6 + 2 * static_cast<float>(k % 7) / 7});
    }
  }
  EXPECT_FALSE(overviewCamera(ground, 400, 300).maxZ);
}

TEST(OverviewCamera, ACloudWithoutACeilingIsShownWholeAndAPointGetsAView) {
  test::SimulatedRoom room(1, 60, 120, false);
  room.dataset.maps.clear();
  // The room without its ceiling (points above 2.5 m gone): nothing covers it, it is shown whole.
  std::vector<std::uint8_t> ceiling(room.dataset.cloud.pointCount(), 0);
  for (std::size_t i = 0; i < ceiling.size(); ++i) ceiling[i] = room.dataset.cloud.globalPosition(i).z() > 2.5;
  room.dataset.cloud.removePoints(ceiling);
  const Overview o = overviewCamera(room.dataset, 400, 300);
  EXPECT_FALSE(o.maxZ);
  EXPECT_EQ(frame(o.camera, room.dataset.cloud, 1e9).outside, 0u);

  core::Dataset one;
  one.cloud.positions.push_back({1, 2, 3});
  const Overview single = overviewCamera(one, 400, 300);
  ASSERT_TRUE(single.camera.validate().ok());
  EXPECT_EQ(frame(single.camera, one.cloud, 1e9).inView, 1u);
  EXPECT_TRUE(overviewCamera(core::Dataset{}, 400, 300).camera.validate().ok());
}

}  // namespace
}  // namespace pcan::selection

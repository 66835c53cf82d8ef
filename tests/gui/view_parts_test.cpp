// The window's arithmetic, without a window: the draw order, the camera, the colour modes, the
// group colours and a shrunk panorama (issue 14). Checked against independent truth: brute-force counts, the
// geometry of a look-at camera, the definition of each mode.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "gui/app/group_colours.h"
#include "gui/panorama/panorama_picture.h"
#include "gui/viewer3d/draw_order.h"
#include "gui/viewer3d/orbit_camera.h"
#include "gui/viewer3d/point_colouring.h"

using namespace pcan;

TEST(LevelOfDetailOrder, IsAPermutationWhoseSlotsAndPointsAreInverse) {
  for (std::uint32_t n : {0u, 1u, 1023u, 1024u, 1025u, 5000u, 1u << 20, 3u * 1024u * 1024u + 17u}) {
    const gui::LevelOfDetailOrder order(n);
    std::vector<std::uint8_t> seen(n, 0);
    for (std::uint32_t s = 0; s < n; ++s) {
      const std::uint32_t p = order.pointAt(s);
      ASSERT_LT(p, n) << "n " << n << " slot " << s;
      ASSERT_EQ(order.slotOf(p), s) << "n " << n;
      ASSERT_EQ(seen[p]++, 0) << "point " << p << " twice, n " << n;
    }
    std::vector<std::uint32_t> ids(n);
    std::iota(ids.begin(), ids.end(), 0u);
    const core::Array<std::uint32_t> permuted = order.permuted<std::uint32_t>(ids);
    for (std::uint32_t s = 0; s < n; s += 97) ASSERT_EQ(permuted[s], order.pointAt(s));
  }
}

TEST(LevelOfDetailOrder, EveryPrefixThinsEveryPartOfTheCloudAlike) {
  // 100 parts of 10 240 points each (as a scan's columns would be); the first k slots should hold
  // k / 100 points of each part, give or take a block's share.
  const std::uint32_t parts = 100, perPart = 10240, n = parts * perPart;
  const gui::LevelOfDetailOrder order(n);
  for (std::uint32_t k : {n / 1000, n / 100, n / 10, n / 3}) {
    std::vector<std::uint32_t> count(parts, 0);
    for (std::uint32_t s = 0; s < k; ++s) ++count[order.pointAt(s) / perPart];
    const auto [lo, hi] = std::minmax_element(count.begin(), count.end());
    const double expected = static_cast<double>(k) / parts;
    EXPECT_GE(*lo, expected * 0.8 - 10) << "prefix " << k;
    EXPECT_LE(*hi, expected * 1.2 + 10) << "prefix " << k;
  }
}

TEST(OrbitCamera, LooksAtItsTargetFromItsEyeAndKeepsThemThroughATurnOfTheUpAxis) {
  gui::OrbitCamera c;
  c.setScene({1, 2, 1}, 5);
  c.lookAt({1, -8, 6}, {1, 2, 1});
  EXPECT_NEAR((c.eye() - Eigen::Vector3d(1, -8, 6)).norm(), 0, 1e-9);
  EXPECT_NEAR((c.target() - Eigen::Vector3d(1, 2, 1)).norm(), 0, 1e-9);
  // The target projects to the middle of the screen.
  const selection::Camera cam = c.camera(800, 600);
  const Eigen::Vector4d clip = cam.projection * cam.view * Eigen::Vector4d(1, 2, 1, 1);
  EXPECT_NEAR(clip.x() / clip.w(), 0, 1e-9);
  EXPECT_NEAR(clip.y() / clip.w(), 0, 1e-9);
  // A model whose up is +y: the same eye and target, and +y now points up on screen.
  c.setUpAxis({0, 1, 0});
  EXPECT_NEAR((c.eye() - Eigen::Vector3d(1, -8, 6)).norm(), 0, 1e-6);
  EXPECT_NEAR((c.target() - Eigen::Vector3d(1, 2, 1)).norm(), 0, 1e-6);
  c.setStandardView(gui::StandardView::Front);
  const selection::Camera front = c.camera(800, 600);
  const Eigen::Vector3d upOnScreen = front.view.block<3, 3>(0, 0) * Eigen::Vector3d::UnitY();
  EXPECT_GT(upOnScreen.y(), 0.99);
}

TEST(OrbitCamera, OrbitKeepsTheTargetAndFlyingKeepsTheEye) {
  gui::OrbitCamera c;
  c.setScene({0, 0, 0}, 4);
  c.lookAt({0, -10, 5}, {0, 0, 0});
  const double distance = c.distance();
  c.orbit(40, -25);
  EXPECT_NEAR(c.target().norm(), 0, 1e-9);
  EXPECT_NEAR((c.eye() - c.target()).norm(), distance, 1e-9);
  const Eigen::Vector3d eye = c.eye();
  c.look(-60, 30);
  EXPECT_NEAR((c.eye() - eye).norm(), 0, 1e-9);
  // Forward by 1 m goes along the view direction.
  const Eigen::Vector3d forward = (c.target() - c.eye()).normalized();
  c.move(1, 0, 0);
  EXPECT_NEAR((c.eye() - (eye + forward)).norm(), 0, 1e-9);
  // A pan drags the scene with the cursor: the target moves opposite to the drag, in the view plane.
  const Eigen::Vector3d before = c.target();
  c.pan(100, 0, 600);
  const selection::Camera cam = c.camera(600, 600);
  const Eigen::Vector3d right = cam.view.block<1, 3>(0, 0).transpose();
  EXPECT_LT((c.target() - before).dot(right), 0);
}

TEST(PointColouring, EachModeShowsWhatItSays) {
  core::PointCloud cloud;
  cloud.resize(1000);
  cloud.normals.resize(1000);
  for (std::uint32_t i = 0; i < 1000; ++i) {
    cloud.positions[i] = {0, 0, static_cast<float>(i) / 100};  // 0 to 10 m high
    cloud.normals[i] = {0, 0, 1};
  }
  gui::RampRange range;
  const auto height = gui::pointColours(cloud, gui::ColourMode::Height, &range);
  EXPECT_NEAR(range.low, 0.1, 0.02);   // the 1st percentile
  EXPECT_NEAR(range.high, 9.89, 0.02);  // the 99th
  EXPECT_EQ(height.front(), gui::rampColour(0));
  EXPECT_EQ(height.back(), gui::rampColour(1));
  EXPECT_GT(height.back().r, height.back().b);  // high is red, low blue
  EXPECT_GT(height.front().b, height.front().r);
  const auto normal = gui::pointColours(cloud, gui::ColourMode::Normal);
  EXPECT_EQ(normal[5], (core::Rgb8{128, 128, 255}));  // +z
  EXPECT_FALSE(gui::available(gui::ColourMode::Own, cloud));
  EXPECT_FALSE(gui::available(gui::ColourMode::Curvature, cloud));
}

TEST(GroupColours, ByLabelEveryGroupOfALabelIsOneColourAndTheListsColourWins) {
  annotation::GroupAttributes a, b, c;
  a.colour = {1, 2, 3}, a.label = "chair";
  b.colour = {4, 5, 6}, b.label = "chair";
  c.colour = {7, 8, 9};  // unlabelled
  gui::GroupColours colours;
  EXPECT_EQ(colours.colourOf(a), a.colour);
  colours.byLabel = true;
  EXPECT_EQ(colours.colourOf(a), colours.colourOf(b));
  EXPECT_NE(colours.colourOf(a), a.colour);
  EXPECT_EQ(colours.colourOf(c), c.colour);
  colours.labelColours["chair"] = {10, 20, 30};
  EXPECT_EQ(colours.colourOf(b), (core::Rgb8{10, 20, 30}));
}

// A shrunk panorama is the mean of the pixels each of its pixels covers. A map with no valid
// pixel is drawn as the invalid checkerboard (8 x 8 cells of two colours), so the truth is known:
// shrunk 8 times, each pixel is one cell's colour; 16 times, the mean of the two.
TEST(PanoramaPicture, ShrunkIsTheMeanOfTheBlockEachPixelCovers) {
  core::Dataset d;
  core::PanoramicMap m;
  m.rows = 32;
  m.cols = 64;
  m.colours.resize(2048);
  m.intensity.resize(2048);
  m.pointIndex.resize(2048);
  std::fill(m.pointIndex.begin(), m.pointIndex.end(), core::kInvalidPoint);
  d.maps.push_back(std::move(m));
  gui::PanoramaPicture picture(d, 0);
  const annotation::Annotation none(0, {2048});
  picture.redrawAll(none, {});
  const auto channels = [](QRgb c) { return std::array<int, 3>{qRed(c), qGreen(c), qBlue(c)}; };
  const QImage cells = picture.shrunk(8, 4);
  std::set<std::array<int, 3>> seen;
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 8; ++x) {
      // The cell's own colour: its top left pixel in the full picture.
      EXPECT_EQ(cells.pixel(x, y) & 0xFFFFFF, picture.pixels()[y * 8 * 64 + x * 8] & 0xFFFFFF) << x << ", " << y;
      seen.insert(channels(cells.pixel(x, y)));
    }
  }
  ASSERT_EQ(seen.size(), 2u) << "two cell colours";
  const QImage mixed = picture.shrunk(4, 2);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 4; ++x) {
      const auto c = channels(mixed.pixel(x, y));
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], ((*seen.begin())[k] + (*seen.rbegin())[k]) / 2.0, 0.51);
    }
  }
  EXPECT_EQ(picture.shrunk(5, 3).size(), QSize(5, 3));  // any size, not only whole factors
}

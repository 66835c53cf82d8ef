// The window's arithmetic, without a window: the draw order, the camera, the colour modes, the
// group colours and a shrunk panorama (issue 14). Checked against independent truth: brute-force counts, the
// geometry of a look-at camera, the definition of each mode.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <memory>
#include <random>
#include <set>

#include "gui/app/group_colours.h"
#include "gui/app/selection_tools.h"
#include "gui/panels/label_keys.h"
#include "gui/panorama/panorama_picture.h"
#include "gui/viewer3d/chunk_positions.h"
#include "gui/viewer3d/draw_order.h"
#include "gui/viewer3d/membership.h"
#include "gui/viewer3d/orbit_camera.h"
#include "gui/viewer3d/point_colouring.h"
#include "document/temporary_selection.h"
#include "selection/camera.h"
#include "spatial/octree.h"

using namespace pcan;

namespace {

// A room's floor and four walls, 10 x 8 x 3 m, sampled at random (the order of a file).
core::PointCloud roomCloud(std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  core::PointCloud c;
  for (std::size_t i = 0; i < count; ++i) {
    const float a = u(rng), b = u(rng);
    switch (rng() % 5) {
      case 0: c.positions.push_back({10 * a, 8 * b, 0}); break;
      case 1: c.positions.push_back({10 * a, 0, 3 * b}); break;
      case 2: c.positions.push_back({10 * a, 8, 3 * b}); break;
      case 3: c.positions.push_back({0, 8 * a, 3 * b}); break;
      default: c.positions.push_back({10, 8 * a, 3 * b}); break;
    }
  }
  return c;
}

Eigen::Vector3f at(const core::PointCloud& cloud, std::uint32_t p) {
  return {cloud.positions[p].x, cloud.positions[p].y, cloud.positions[p].z};
}

}  // namespace

TEST(DrawOrder, PagesCoverEveryPointOnceAndSlotsAndPointsAreInverse) {
  for (std::size_t n : {0u, 1u, 2u, 999u, 20000u}) {
    for (std::uint32_t pagePoints : {1u, 7u, 1000u, 1u << 15}) {
      const core::PointCloud cloud = roomCloud(n, static_cast<std::uint32_t>(n + pagePoints));
      const gui::DrawOrder order(std::make_shared<const spatial::Octree>(cloud, 16), pagePoints);
      ASSERT_EQ(order.size(), n);
      std::vector<std::uint8_t> seenPoint(n, 0), seenSlot(n, 0);
      for (std::size_t k = 0; k < order.pages().size(); ++k) {
        const gui::DrawOrder::Page& page = order.pages()[k];
        ASSERT_GE(page.count, 1u);
        ASSERT_LE(page.count, pagePoints);
        std::uint32_t ranged = 0;
        order.forEachRange(page, 0, page.count, [&](std::uint32_t, std::uint32_t c) { ranged += c; });
        ASSERT_EQ(ranged, page.count) << "a page's ranges hold its ranks";
        for (std::uint32_t r = 0; r < page.count; ++r) {
          const std::uint32_t p = order.pointOfRank(page, r), s = order.slotOfRank(page, r);
          ASSERT_LT(p, n);
          ASSERT_LT(s, n);
          ASSERT_EQ(order.slotOf(p), s) << "n " << n << " page size " << pagePoints;
          ASSERT_EQ(order.pointAt(s), p);
          ASSERT_EQ(order.pageOf(s), k);
          ASSERT_EQ(seenPoint[p]++, 0) << "point " << p << " twice";
          ASSERT_EQ(seenSlot[s]++, 0) << "slot " << s << " twice";
          // The page's box holds its points (the frame culls by it).
          ASSERT_TRUE(page.bounds.contains(at(cloud, p))) << "point " << p << " outside its page's box";
        }
        // A buffer filled up to any slot holds a first few ranks of the page, as many as say so.
        for (std::uint32_t filled : {0u, static_cast<std::uint32_t>(n / 64), static_cast<std::uint32_t>(n / 3),
                                     static_cast<std::uint32_t>(n)}) {
          const std::uint32_t below = order.ranksBelow(page, filled);
          for (std::uint32_t r = 0; r < page.count; ++r) {
            ASSERT_EQ(order.slotOfRank(page, r) < filled, r < below) << "rank " << r << " filled " << filled;
          }
        }
      }
      std::vector<std::uint32_t> ids(n);
      std::iota(ids.begin(), ids.end(), 0u);
      const core::Array<std::uint32_t> permuted = order.permuted(std::span<const std::uint32_t>(ids));
      for (std::uint32_t s = 0; s < n; ++s) ASSERT_EQ(permuted[s], order.pointAt(s));
      if (n > 10) {
        std::vector<std::uint32_t> part(n / 3);
        order.gather(std::span<const std::uint32_t>(ids), 5, static_cast<std::uint32_t>(part.size()), part.data());
        for (std::uint32_t i = 0; i < part.size(); ++i) ASSERT_EQ(part[i], order.pointAt(5 + i));
      }
    }
  }
}

TEST(DrawOrder, TheFirstSlotsAreAThinVersionOfTheWholeCloud) {
  // What goes up first while a scan opens: about the first 1/64 of the slots hold 1/64 of every
  // page (rounded up), so of every part of the room, and no more of any.
  const core::PointCloud cloud = roomCloud(60000, 3);
  const gui::DrawOrder order(std::make_shared<const spatial::Octree>(cloud), 2000);
  ASSERT_GT(order.pages().size(), 20u);
  std::uint32_t first = 0;
  for (const gui::DrawOrder::Page& page : order.pages()) first += gui::DrawOrder::levelEnd(page.count, 0);
  EXPECT_LE(first, order.size() / 64 + order.pages().size());
  std::vector<std::uint32_t> perPage(order.pages().size(), 0);
  for (std::uint32_t s = 0; s < first; ++s) ++perPage[order.pageOf(s)];
  for (std::size_t k = 0; k < perPage.size(); ++k) {
    const std::uint32_t n = order.pages()[k].count;
    EXPECT_EQ(perPage[k], (n + 63) / 64) << "page " << k << " of " << n << " points";
    EXPECT_EQ(order.ranksBelow(order.pages()[k], first), (n + 63) / 64);
  }
}

TEST(DrawOrder, EveryPrefixOfAPageThinsEveryPartOfItAlike) {
  // One page of a 20 x 8 m floor; its first k slots should hold k / n of the points of each of its
  // 40 squares of 2 x 2 m, within a few points (a random k would miss by about the square root).
  const std::size_t n = 32000;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  core::PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) cloud.positions.push_back({20 * u(rng), 8 * u(rng), 0});
  const gui::DrawOrder order(std::make_shared<const spatial::Octree>(cloud), 1u << 15);
  ASSERT_EQ(order.pages().size(), 1u);
  const auto square = [&](std::uint32_t p) {
    const Eigen::Vector3f v = at(cloud, p);
    return std::min(static_cast<int>(v.x() / 2), 9) * 4 + std::min(static_cast<int>(v.y() / 2), 3);
  };
  std::vector<int> all(40, 0);
  for (std::uint32_t p = 0; p < n; ++p) ++all[square(p)];
  for (std::uint32_t k : {400u, 1600u, 8000u}) {
    std::vector<int> count(40, 0);
    for (std::uint32_t r = 0; r < k; ++r) ++count[square(order.pointOfRank(order.pages()[0], r))];
    double worst = 0;
    for (int q = 0; q < 40; ++q) worst = std::max(worst, std::abs(count[q] - all[q] * static_cast<double>(k) / n));
    const double randomSpread = std::sqrt(k / 40.0);  // one standard deviation of a random prefix
    EXPECT_LE(worst, 1.5 * randomSpread + 2) << "prefix " << k;
  }
}

TEST(DrawOrder, AFrameSeesEveryPageWithAPointInViewAndNoneWhollyOutside) {
  const core::PointCloud cloud = roomCloud(60000, 9);
  const gui::DrawOrder order(std::make_shared<const spatial::Octree>(cloud), 500);
  // Standing in the room's corner, looking along the long wall: much of the room is behind.
  const selection::Camera camera =
      selection::Camera::lookingAt({1, 1, 1.5}, {9, 3, 1.2}, 50, 400, 300, 0.1, 100);
  const Eigen::Matrix4f toClip = (camera.projection * camera.view).cast<float>();
  const float maxZ = 2.5f;
  const std::vector<gui::DrawOrder::Visible> visible = order.visiblePages(toClip, maxZ);
  std::vector<std::uint8_t> isVisible(order.pages().size(), 0);
  for (const auto& v : visible) isVisible[v.page] = 1;
  for (std::size_t i = 1; i < visible.size(); ++i) ASSERT_LE(visible[i - 1].depth, visible[i].depth) << "nearest first";
  // Brute force: a point inside the clip volume and under the cut must have its page in the list.
  std::size_t pointsInView = 0;
  std::vector<std::uint8_t> hasPointInView(order.pages().size(), 0);
  for (std::uint32_t p = 0; p < cloud.positions.size(); ++p) {
    const Eigen::Vector4f clip = toClip * at(cloud, p).homogeneous();
    const bool inside = clip.w() > 0 && (clip.head<3>().array().abs() <= clip.w()).all() && at(cloud, p).z() <= maxZ;
    if (!inside) continue;
    ++pointsInView;
    const std::size_t page = order.pageOf(order.slotOf(p));
    hasPointInView[page] = 1;
    ASSERT_TRUE(isVisible[page]) << "point " << p << " is in view but its page is not drawn";
  }
  ASSERT_GT(pointsInView, 1000u);
  // Culling must leave out most of what is not in view: a page listed without a point in view
  // can only be one whose box, not its points, meets the view.
  std::size_t listedWithout = 0;
  for (std::size_t k = 0; k < isVisible.size(); ++k) listedWithout += isVisible[k] && !hasPointInView[k];
  EXPECT_LT(visible.size(), order.pages().size() * 3 / 4) << "a third of the room is behind the eye";
  EXPECT_LT(listedWithout, visible.size() / 2);
}

TEST(DrawOrder, ABudgetIsSharedByScreenAreaNearerPagesDenser) {
  const core::PointCloud cloud = roomCloud(60000, 11);
  const gui::DrawOrder order(std::make_shared<const spatial::Octree>(cloud), 500);
  const selection::Camera camera = selection::Camera::lookingAt({5, -6, 6}, {5, 4, 0}, 60, 400, 300, 0.1, 100);
  const Eigen::Matrix4f toClip = (camera.projection * camera.view).cast<float>();
  std::vector<gui::DrawOrder::Visible> visible = order.visiblePages(toClip, 1e30f);
  std::size_t total = 0;
  for (const auto& v : visible) total += order.pages()[v.page].count;
  ASSERT_GT(total, 20000u);
  for (std::size_t budget : {std::size_t{2000}, std::size_t{10000}, total - 1}) {
    EXPECT_TRUE(order.shareBudget(visible, budget));
    std::size_t sum = 0;
    for (const auto& v : visible) {
      ASSERT_LE(v.share, order.pages()[v.page].count);
      sum += v.share;
    }
    EXPECT_LE(sum, budget);
    EXPECT_GE(sum + visible.size(), budget) << "the budget is spent, but for rounding";
    // Where neither page is drawn whole, the share per unit of screen area is the same: a page
    // twice as large on screen gets twice the points (give or take one for rounding).
    for (const auto& a : visible) {
      for (const auto& b : visible) {
        if (a.share >= order.pages()[a.page].count || b.share >= order.pages()[b.page].count) continue;
        ASSERT_NEAR(a.share / static_cast<double>(a.area), b.share / static_cast<double>(b.area),
                    1.0 / a.area + 1.0 / b.area)
            << "budget " << budget;
      }
    }
  }
  // A page's area is its extent over its distance squared: nearer is denser.
  for (const auto& v : visible) {
    const gui::DrawOrder::Page& page = order.pages()[v.page];
    if (v.depth > (page.bounds.max - page.bounds.min).norm()) {
      EXPECT_NEAR(v.area, page.extent / (v.depth * v.depth), 1e-3f * v.area);
    }
  }
  EXPECT_FALSE(order.shareBudget(visible, total)) << "all fits";
  for (const auto& v : visible) EXPECT_EQ(v.share, order.pages()[v.page].count);
}

TEST(ChunkPositions, ARoomsChunkIsSixBytesAPointWithinHalfAStepOfEachPoint) {
  const core::PointCloud cloud = roomCloud(20000, 5);  // 10 x 8 x 3 m
  std::vector<std::uint16_t> counts(3 * cloud.pointCount());
  const gui::ChunkPositions chunk = gui::chunkPositions(std::span(cloud.positions.data(), cloud.positions.size()), counts);
  ASSERT_TRUE(chunk.quantised());
  EXPECT_EQ(chunk.size(), cloud.pointCount());
  EXPECT_EQ(chunk.bytes(), 6 * cloud.pointCount());
  EXPECT_LE(chunk.step.maxCoeff(), gui::ChunkPositions::kMaxStepM);
  // The box's corners are counts 0 and 65535: the step is the box over 65535.
  EXPECT_NEAR(chunk.step.x(), 10.0f / 65535, 1e-7f);
  EXPECT_NEAR(chunk.step.z(), 3.0f / 65535, 1e-7f);
  float worst = 0;
  for (std::uint32_t p = 0; p < cloud.pointCount(); ++p) {
    worst = std::max(worst, (chunk.at(p) - at(cloud, p)).cwiseAbs().cwiseQuotient(chunk.step).maxCoeff());
  }
  EXPECT_LE(worst, 0.5f + 1e-2f) << "steps off, at worst";
}

TEST(ChunkPositions, ABoxTooLargeForItsStepKeepsFloatsAndAFlatOneQuantises) {
  core::PointCloud cloud = roomCloud(1000, 6);
  cloud.positions.push_back({60, 4, 1});  // seen through a window: the box is 60 m long
  std::vector<std::uint16_t> counts(3 * cloud.pointCount());
  const gui::ChunkPositions far = gui::chunkPositions(std::span(cloud.positions.data(), cloud.positions.size()), counts);
  ASSERT_FALSE(far.quantised());
  EXPECT_EQ(far.bytes(), 12 * cloud.pointCount());
  for (std::uint32_t p = 0; p < cloud.pointCount(); ++p) ASSERT_EQ(far.at(p), at(cloud, p));
  // A coarser step allowed quantises it.
  EXPECT_TRUE(gui::chunkPositions(std::span(cloud.positions.data(), cloud.positions.size()), counts, 0.001f).quantised());
  // Every point at one height: that axis's step is any, its counts 0.
  const std::vector<core::Vec3f> floor{{0, 0, 1.5f}, {2, 1, 1.5f}, {1, 3, 1.5f}};
  const gui::ChunkPositions flat = gui::chunkPositions(std::span(floor), counts);
  ASSERT_TRUE(flat.quantised());
  for (std::size_t p = 0; p < floor.size(); ++p) {
    EXPECT_NEAR((flat.at(p) - Eigen::Vector3f(floor[p].x, floor[p].y, floor[p].z)).norm(), 0, 1e-4f);
  }
  EXPECT_EQ(gui::chunkPositions({}, {}).size(), 0u);
}

TEST(Membership, SixteenBitsHoldFifteenBitGroupIdsAndTheSelectionThirtyTwoTheRest) {
  const gui::Membership narrow{false}, wide{true};
  EXPECT_EQ(narrow.bytes(), 2u);
  EXPECT_EQ(narrow.encode(3, true), 0x8003u);
  EXPECT_EQ(narrow.encode(core::kNoGroup, false), 0x7FFFu);
  EXPECT_EQ(narrow.encode(0x7FFE, false), 0x7FFEu);
  EXPECT_TRUE(gui::Membership::fitsNarrow(0x7FFF)) << "ids up to 0x7FFE";
  EXPECT_FALSE(gui::Membership::fitsNarrow(0x8000));
  EXPECT_EQ(wide.bytes(), 4u);
  EXPECT_EQ(wide.encode(3, true), 0x80000003u);
  EXPECT_EQ(wide.encode(core::kNoGroup, true), 0xFFFFFFFFu);
  EXPECT_EQ(wide.encode(0x7FFF, false), 0x7FFFu);
  // What the shader reads back: selected when at or past the bit, the group below it.
  for (const gui::Membership& m : {narrow, wide}) {
    for (std::uint32_t group : {0u, 1u, 0x7FFEu}) {
      for (bool selected : {false, true}) {
        const std::uint32_t v = m.encode(group, selected);
        EXPECT_EQ(v >= m.selectedBit(), selected);
        EXPECT_EQ(selected ? v - m.selectedBit() : v, group);
      }
    }
  }
}

TEST(SelectionTools, TheKeysHeldSayHowAToolsAnswerMeetsTheSelection) {
  using selection::CombineMode;
  EXPECT_EQ(gui::combineModeFor({}), CombineMode::Replace);
  EXPECT_EQ(gui::combineModeFor(Qt::ShiftModifier), CombineMode::Add);
  EXPECT_EQ(gui::combineModeFor(Qt::AltModifier), CombineMode::Subtract);
  EXPECT_EQ(gui::combineModeFor(Qt::ShiftModifier | Qt::AltModifier), CombineMode::Intersect);
  // Ctrl is the camera's: the views never ask with it held, and it changes nothing here.
  EXPECT_EQ(gui::combineModeFor(Qt::ControlModifier | Qt::ShiftModifier), CombineMode::Add);
}

TEST(LabelKeys, DigitsFirstThenTheFreeLettersAndALabelKeepsItsKey) {
  gui::LabelKeys keys(QSet<QChar>{'N', 'P', 'R', 'H'});
  ASSERT_EQ(keys.keysOffered().size(), 9u + 26u - 4u);
  EXPECT_EQ(keys.keysOffered()[9], QChar('A'));
  EXPECT_TRUE(std::find(keys.keysOffered().begin(), keys.keysOffered().end(), QChar('N')) == keys.keysOffered().end());

  // Typed labels take keys in the order they came; again, or empty, they take none.
  EXPECT_TRUE(keys.add({"chair", "table"}));
  EXPECT_FALSE(keys.add({"table", ""}));
  ASSERT_EQ(keys.keys().size(), 2u);
  EXPECT_EQ(keys.labelFor('1'), "chair");
  EXPECT_EQ(keys.labelFor('2'), "table");
  EXPECT_FALSE(keys.labelFor('3'));

  // A list's order first, then the labels that had keys and are not in it.
  keys.setList({"wall", "floor", "table"});
  EXPECT_EQ(keys.labelFor('1'), "wall");
  EXPECT_EQ(keys.labelFor('2'), "floor");
  EXPECT_EQ(keys.labelFor('3'), "table");
  EXPECT_EQ(keys.labelFor('4'), "chair");

  // Letters after 9, skipping the window's; a letter is found whatever its case; past the last
  // key, labels are kept without one.
  QStringList many;
  for (int i = 0; i < 40; ++i) many << QString("label%1").arg(i);
  keys.add(many);
  EXPECT_EQ(keys.labelFor('A'), "label5");  // 4 labels + label0..label4 took 1-9
  EXPECT_EQ(keys.labelFor('a'), "label5");
  EXPECT_EQ(keys.labelFor('O'), "label17");  // A..M less H (12 letters), N skipped, then O
  EXPECT_EQ(keys.keys().size(), keys.keysOffered().size());
  EXPECT_EQ(keys.withoutKey().size(), 44u - keys.keysOffered().size());
  EXPECT_EQ(keys.keys().back().label, QString("label%1").arg(keys.keysOffered().size() - 5));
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

TEST(PanoramaPicture, EveryPixelRedrawnInRowsIsWhatEachPixelDrawnAloneIs) {
  // A small scan whose elevation grows with the row and azimuth with the column, so the picture
  // is flipped both ways (uprightLayout); every 7th pixel invalid; two groups and a selection.
  const std::uint32_t rows = 12, cols = 20;
  core::Dataset d;
  core::PanoramicMap m;
  m.rows = rows, m.cols = cols, m.hasColour = true;
  m.allocatePixels();
  for (std::uint32_t row = 0; row < rows; ++row) {
    for (std::uint32_t col = 0; col < cols; ++col) {
      const std::uint32_t px = row * cols + col;
      m.colours[px] = {static_cast<std::uint8_t>(10 * col), static_cast<std::uint8_t>(20 * row), 99};
      m.intensity[px] = 0.5f;
      if (px % 7 == 3) {
        m.pointIndex[px] = core::kInvalidPoint;
        continue;
      }
      m.pointIndex[px] = static_cast<std::int32_t>(d.cloud.positions.size());
      const double azimuth = 3.0 * col / cols, elevation = 0.1 * (static_cast<double>(row) - 6);
      d.cloud.positions.push_back({static_cast<float>(5 * std::cos(elevation) * std::cos(azimuth)),
                                   static_cast<float>(5 * std::cos(elevation) * std::sin(azimuth)),
                                   static_cast<float>(5 * std::sin(elevation))});
      d.cloud.scanIndex.push_back(0), d.cloud.row.push_back(row), d.cloud.col.push_back(col);
    }
  }
  d.maps.push_back(std::move(m));
  const std::size_t n = d.cloud.positions.size();
  annotation::Annotation a(n, {std::uint64_t{rows} * cols});
  const std::uint32_t g1 = a.createGroup().value(), g2 = a.createGroup().value();
  std::vector<std::uint32_t> first, second;
  for (std::uint32_t p = 0; p < n; ++p) (p % 3 == 0 ? first : p % 3 == 1 ? second : first).push_back(p);
  first.resize(first.size() / 2);
  ASSERT_TRUE(a.add(g1, first, std::vector<core::InvalidPixelRef>{{0, 3}}));
  ASSERT_TRUE(a.add(g2, second));
  document::TemporarySelection selection;
  for (std::uint32_t p = 0; p < n; p += 5) selection.points.push_back(p);

  gui::PanoramaPicture rowsAtOnce(d, 0), pixelByPixel(d, 0);
  ASSERT_TRUE(rowsAtOnce.layout().flipRows && rowsAtOnce.layout().flipCols) << "the test means both flips";
  rowsAtOnce.redrawAll(a, selection);  // every pixel, row by row
  // The other picture: drawn without the selection, then every pixel drawn again one by one
  // (a selection's redraw draws each of its pixels alone).
  pixelByPixel.redrawAll(a, {});
  document::TemporarySelection everything = selection;
  for (std::uint32_t px = 0; px < rows * cols; ++px) {
    if (px % 7 == 3) everything.pixels.push_back({0, px});
  }
  everything.points.clear();
  for (std::uint32_t p = 0; p < n; ++p) everything.points.push_back(p);
  pixelByPixel.redrawSelection(everything, selection, a);
  for (std::uint32_t i = 0; i < rows * cols; ++i) {
    ASSERT_EQ(rowsAtOnce.pixels()[i], pixelByPixel.pixels()[i]) << "picture pixel " << i;
  }
}

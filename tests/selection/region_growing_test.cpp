#include "selection/region_growing.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <deque>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <variant>

#include "selection/similarity_keys.h"
#include "simulated_room.h"
#include "spatial/range_jump.h"

namespace pcan::selection {
namespace {

// A scan of a plane z = 0 (pixel (r, c) at (c, r, 0)) from a scanner 60 above its middle, with
// blocky colours plus noise, some invalid pixels (which keep a colour), and per-point normals that
// tilt slowly with a few sharp creases. With `withStep`, the points of a block of pixels (rows
// [rows/4, rows/2), columns [cols/3, 2 cols/3)) are pulled halfway to the scanner along their
// beams: a range jump all round the block, the same colours and normals across it.
core::Dataset makeMap(std::uint32_t rows, std::uint32_t cols, std::uint32_t seed, bool withStep = true) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(-6, 6);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  core::Dataset d;
  core::PanoramicMap m;
  m.rows = rows;
  m.cols = cols;
  m.viewpoint = Eigen::Vector3d(cols / 2.0, rows / 2.0, -60.0);
  m.allocatePixels();
  for (std::uint32_t r = 0; r < rows; ++r) {
    for (std::uint32_t c = 0; c < cols; ++c) {
      const std::uint32_t p = r * cols + c;
      const int block = static_cast<int>((r / 7 + c / 9) % 3);
      auto channel = [&](int base) { return static_cast<std::uint8_t>(std::clamp(base + noise(rng), 0, 255)); };
      m.colours[p] = {channel(60 + 50 * block), channel(100), channel(200 - 40 * block)};
      m.intensity[p] = 0.5f;
      if (u(rng) < 0.08f) {
        m.pointIndex[p] = core::kInvalidPoint;
        continue;
      }
      m.pointIndex[p] = static_cast<std::int32_t>(d.cloud.positions.size());
      const bool stepped = withStep && r >= rows / 4 && r < rows / 2 && c >= cols / 3 && c < 2 * cols / 3;
      const Eigen::Vector3d at = Eigen::Vector3d(c, r, 0.0), pulled = stepped ? (at + m.viewpoint) / 2.0 : at;
      d.cloud.positions.push_back({static_cast<float>(pulled.x()), static_cast<float>(pulled.y()),
                                   static_cast<float>(pulled.z())});
      const float tilt = 0.02f * static_cast<float>(c) + (c % 17 == 0 ? 0.6f : 0.0f) + 0.005f * u(rng);
      d.cloud.normals.push_back({std::sin(tilt), 0.0f, std::cos(tilt)});
    }
  }
  d.maps.push_back(std::move(m));
  return d;
}

// The range-jump rule of spatial/range_jump.h, in double and by atan2: two valid pixels are on
// different surfaces when their points are kRangeJumpRatio times the nearer one's range times the
// angle between their beams apart, or more.
bool acrossRangeJump(const core::Dataset& d, std::uint32_t u, std::uint32_t v) {
  const core::PanoramicMap& m = d.maps[0];
  if (m.pointIndex[u] < 0 || m.pointIndex[v] < 0) return false;
  const auto offset = [&](std::uint32_t p) -> Eigen::Vector3d {
    const core::Vec3f& q = d.cloud.positions[static_cast<std::size_t>(m.pointIndex[p])];
    return Eigen::Vector3d(q.x, q.y, q.z) + d.cloud.origin - m.viewpoint;
  };
  const Eigen::Vector3d a = offset(u), b = offset(v);
  const double beams = std::atan2(a.cross(b).norm(), a.dot(b));
  return (a - b).norm() >= spatial::kRangeJumpRatio * std::min(a.norm(), b.norm()) * beams;
}

// In double and by atan2, which stays exact for tiny angles and normals a little off unit length
// (acos of their dot product is off by 0.002 degree at 0.2 degree).
double angleDegrees(const core::Vec3f& a, const core::Vec3f& b) {
  const Eigen::Vector3d x(a.x, a.y, a.z), y(b.x, b.y, b.z);
  return std::atan2(x.cross(y).norm(), x.dot(y)) * 180.0 / std::numbers::pi;
}

// Listing 3.2 of the thesis, as written: breadth first from the seed, a neighbour joins when its
// colour distance to (or normal angle from) the pixel it grows from is at most the threshold; and
// (not in the thesis) never across a range jump.
std::set<std::uint32_t> thesisRegion(const core::Dataset& d, std::uint32_t seed, Similarity s, double threshold) {
  const core::PanoramicMap& m = d.maps[0];
  std::set<std::uint32_t> region{seed};
  std::deque<std::uint32_t> grow{seed};
  while (!grow.empty()) {
    const std::uint32_t u = grow.front();
    grow.pop_front();
    const int ur = static_cast<int>(u / m.cols), uc = static_cast<int>(u % m.cols);
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const int r = ur + dr, c = uc + dc;
        if ((dr == 0 && dc == 0) || r < 0 || c < 0 || r >= static_cast<int>(m.rows) || c >= static_cast<int>(m.cols))
          continue;
        const std::uint32_t v = static_cast<std::uint32_t>(r) * m.cols + static_cast<std::uint32_t>(c);
        bool similar;
        if (acrossRangeJump(d, u, v)) {
          similar = false;
        } else if (s == Similarity::Colour) {
          const double dr2 = m.colours[u].r - m.colours[v].r, dg = m.colours[u].g - m.colours[v].g,
                       db = m.colours[u].b - m.colours[v].b;
          similar = std::sqrt(dr2 * dr2 + dg * dg + db * db) <= threshold;
        } else {
          similar = m.pointIndex[u] >= 0 && m.pointIndex[v] >= 0 &&
                    angleDegrees(d.cloud.normals[m.pointIndex[u]], d.cloud.normals[m.pointIndex[v]]) <= threshold;
        }
        if (similar && region.insert(v).second) grow.push_back(v);
      }
    }
  }
  return region;
}

std::set<std::uint32_t> pixelsOf(const RegionGrowth& g, double threshold) {
  const auto span = g.pixels(threshold);
  return {span.begin(), span.end()};
}

// The upward faces (true instances) of one simulated object, lowest first: a table's top, a
// chair's seat then the top edge of its back, a shelf's boards.
std::vector<std::uint32_t> upwardFaces(const test::SimulatedRoom& room, const std::string& object) {
  std::vector<std::pair<double, std::uint32_t>> found;
  for (const auto& surface : room.scene.surfaces()) {
    const auto* patch = std::get_if<simulation::PlanarPatch>(&surface.shape);
    if (surface.objectName == object && patch != nullptr && patch->u.cross(patch->v).z() > 0.99) {
      found.emplace_back(patch->origin.z(), surface.instanceId);
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<std::uint32_t> faces;
  for (const auto& f : found) faces.push_back(f.second);
  return faces;
}

// Of a growth on map 0, against the truth: the share of the surface's visible pixels it takes, the
// same for the surface's interior (pixels whose 7 x 7 window shows only it), and the share of its
// own points that lie on other surfaces.
struct SurfaceShare {
  double ofSurface = 0, ofInterior = 0, others = 0;
};

SurfaceShare shareOfSurface(const test::SimulatedRoom& room, const RegionGrowth& g, double threshold,
                            std::uint32_t instance) {
  const core::PanoramicMap& m = room.dataset.maps[0];
  std::set<std::uint32_t> grown;
  for (std::uint32_t p : g.pixels(threshold)) grown.insert(p);
  std::size_t visible = 0, taken = 0, interior = 0, interiorTaken = 0, wrong = 0;
  for (std::uint32_t p = 0; p < m.pixelCount(); ++p) {
    const bool in = grown.count(p) > 0;
    if (room.instanceOfPixel(0, p) != instance) {
      wrong += in && m.pointIndex[p] >= 0;
      continue;
    }
    ++visible;
    taken += in;
    if (room.instanceWindowCount(0, p, instance) == 49) ++interior, interiorTaken += in;
  }
  const auto share = [](std::size_t part, std::size_t whole) {
    return static_cast<double>(part) / static_cast<double>(std::max<std::size_t>(1, whole));
  };
  return {share(taken, visible), share(interiorTaken, interior), share(wrong, taken + wrong)};
}

TEST(RegionGrowing, ColourRegionEqualsTheThesisAlgorithmAtEveryThreshold) {
  for (std::uint32_t seed : {1u, 2u}) {
    const core::Dataset d = makeMap(40, 70, seed);
    const std::uint32_t start = 13 * 70 + 21;
    auto g = RegionGrowth::grow(d, 0, 13, 21, Similarity::Colour);
    ASSERT_TRUE(g.ok());
    for (double t : {0.0, 3.0, 7.5, 9.9, 12.0, 16.1, 25.0, 60.0, 500.0}) {
      EXPECT_EQ(pixelsOf(g.value(), t), thesisRegion(d, start, Similarity::Colour, t)) << "threshold " << t;
    }
  }
}

TEST(RegionGrowing, NormalRegionIsWithinAHundredthOfADegreeOfTheThesisAlgorithm) {
  const core::Dataset d = makeMap(40, 70, 3);
  const std::uint32_t start = 15 * 70 + 30;  // on the step
  ASSERT_GE(d.maps[0].pointIndex[start], 0);
  auto g = RegionGrowth::grow(d, 0, 15, 30, Similarity::Normal);
  ASSERT_TRUE(g.ok());
  for (double t : {0.5, 1.5, 2.0, 3.3, 5.0, 20.0, 40.0}) {
    const auto ours = pixelsOf(g.value(), t);
    const auto exact = thesisRegion(d, start, Similarity::Normal, t);
    const auto looser = thesisRegion(d, start, Similarity::Normal, t - 0.011);
    EXPECT_TRUE(std::includes(exact.begin(), exact.end(), ours.begin(), ours.end())) << t;
    EXPECT_TRUE(std::includes(ours.begin(), ours.end(), looser.begin(), looser.end())) << t;
    EXPECT_GT(ours.size(), 1u) << t;
  }
}

TEST(RegionGrowing, AngleKeysRoundTheAngleUpToAHundredth) {
  const AngleKeys keys;
  std::mt19937 rng(4);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) {
    Eigen::Vector3f a(n(rng), n(rng), n(rng)),
        b = a + Eigen::Vector3f(n(rng), n(rng), n(rng)) * (i % 5 == 0 ? 1.0f : 0.01f);
    a.normalize();
    b.normalize();
    const core::Vec3f va{a.x(), a.y(), a.z()}, vb{b.x(), b.y(), b.z()};
    const double angle = angleDegrees(va, vb);
    const double keyed = keys.key(va, vb) * AngleKeys::kDegreesPerKey;
    EXPECT_GE(keyed, angle - 1e-4) << i;  // float normals: about 1e-5 degree
    EXPECT_LE(keyed, angle + 0.01 + 1e-4) << i;
  }
  EXPECT_EQ(keys.key({0, 0, 1}, {0, 0, 1}), 0u);
  EXPECT_GE(keys.key({0, 0, 1}, {0, 0, -1}), AngleKeys::kMaxKey - 2);  // float sin(89.99 deg) is 1
}

// Every pixel's join threshold is its minimax path cost from the seed (brute force: relax every
// 8-neighbour step not across a range jump until nothing changes), and one hierarchy serves many seeds, whose runs nest.
TEST(RegionGrowing, JoinThresholdIsTheMinimaxPathCostForEverySeedOfOneHierarchy) {
  const core::Dataset d = makeMap(25, 31, 8);
  const core::PanoramicMap& m = d.maps[0];
  auto built = RegionHierarchy::build(d, 0, Similarity::Colour);
  ASSERT_TRUE(built.ok());
  const auto hierarchy = std::make_shared<const RegionHierarchy>(std::move(built).value());
  for (std::uint32_t seed : {0u, 262u, 400u, 25u * 31u - 1u}) {  // 262: on the step
    std::vector<double> cost(m.pixelCount(), std::numeric_limits<double>::infinity());
    cost[seed] = 0;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t u = 0; u < m.pixelCount(); ++u) {
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int r = static_cast<int>(u / m.cols) + dr, c = static_cast<int>(u % m.cols) + dc;
            if (r < 0 || c < 0 || r >= static_cast<int>(m.rows) || c >= static_cast<int>(m.cols)) continue;
            const std::uint32_t v = static_cast<std::uint32_t>(r) * m.cols + static_cast<std::uint32_t>(c);
            if (acrossRangeJump(d, static_cast<std::uint32_t>(u), v)) continue;
            const double dR = m.colours[u].r - m.colours[v].r, dG = m.colours[u].g - m.colours[v].g,
                         dB = m.colours[u].b - m.colours[v].b;
            const double through = std::max(cost[u], std::sqrt(dR * dR + dG * dG + dB * dB));
            if (through < cost[v]) cost[v] = through, changed = true;
          }
        }
      }
    }
    auto g = RegionGrowth::grow(hierarchy, seed / m.cols, seed % m.cols);
    ASSERT_TRUE(g.ok());
    for (std::uint32_t p = 0; p < 25u * 31u; ++p) EXPECT_NEAR(g.value().joinThreshold(p), cost[p], 1e-9) << p;
    std::span<const std::uint32_t> last = g.value().pixels(-1);
    EXPECT_EQ(last.size(), 1u);
    EXPECT_EQ(last.front(), seed);
    for (double t : {2.0, 5.0, 9.0, 14.0, 30.0, 1000.0}) {
      const std::span<const std::uint32_t> run = g.value().pixels(t);
      EXPECT_LE(run.data(), last.data());
      EXPECT_GE(run.data() + run.size(), last.data() + last.size());
      for (std::uint32_t p : run) EXPECT_LE(cost[p], t);
      EXPECT_EQ(run.size(), static_cast<std::size_t>(std::count_if(cost.begin(), cost.end(), [&](double c) { return c <= t; })));
      last = run;
    }
  }
}

TEST(RegionGrowing, SplitsValidPointsFromInvalidPixels) {
  const core::Dataset d = makeMap(30, 30, 5, false);
  auto g = RegionGrowth::grow(d, 0, 10, 10, Similarity::Colour);
  ASSERT_TRUE(g.ok());
  const PixelSelection s = g.value().at(1000.0);  // everything
  EXPECT_EQ(s.points.size(), d.cloud.pointCount());
  EXPECT_EQ(s.points.size() + s.invalidPixels.size(), 900u);
  for (std::uint32_t p : s.invalidPixels) EXPECT_LT(d.maps[0].pointIndex[p], 0);
  EXPECT_TRUE(std::is_sorted(s.points.begin(), s.points.end()));
  EXPECT_EQ(g.value().joinThreshold(10 * 30 + 10), 0.0);
}

TEST(RegionGrowing, RefusesBadSeedsWithAClearError) {
  const core::Dataset d = makeMap(20, 20, 6);
  EXPECT_FALSE(RegionGrowth::grow(d, 0, 20, 0, Similarity::Colour).ok());  // outside
  EXPECT_FALSE(RegionGrowth::grow(d, 1, 0, 0, Similarity::Colour).ok());   // no such scan
  std::uint32_t invalid = 0;
  while (d.maps[0].pointIndex[invalid] >= 0) ++invalid;
  const auto r = RegionGrowth::grow(d, 0, invalid / 20, invalid % 20, Similarity::Normal);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("invalid"), std::string::npos);
  // Colour growing from an invalid pixel is allowed: it has a colour.
  EXPECT_TRUE(RegionGrowth::grow(d, 0, invalid / 20, invalid % 20, Similarity::Colour).ok());
}

TEST(RegionGrowing, DragMapsTheMouseDistanceOntoTheRange) {
  EXPECT_DOUBLE_EQ(thresholdForDrag(0, 100, 0, 90), 0);
  EXPECT_DOUBLE_EQ(thresholdForDrag(50, 100, 0, 90), 45);
  EXPECT_DOUBLE_EQ(thresholdForDrag(500, 100, 0, 90), 90);
  EXPECT_DOUBLE_EQ(thresholdForDrag(10, 0, 5, 90), 5);
}

// The pixels of `m` 8-connected to `seed` through pixels for which `inside` holds (the seed included).
template <typename Inside>
std::set<std::uint32_t> floodOf(const core::PanoramicMap& m, std::uint32_t seed, const Inside& inside) {
  std::set<std::uint32_t> reached{seed};
  std::deque<std::uint32_t> queue{seed};
  while (!queue.empty()) {
    const std::uint32_t u = queue.front();
    queue.pop_front();
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const int r = static_cast<int>(u / m.cols) + dr, c = static_cast<int>(u % m.cols) + dc;
        if (r < 0 || c < 0 || r >= static_cast<int>(m.rows) || c >= static_cast<int>(m.cols)) continue;
        const std::uint32_t v = static_cast<std::uint32_t>(r) * m.cols + static_cast<std::uint32_t>(c);
        if (inside(v) && reached.insert(v).second) queue.push_back(v);
      }
    }
  }
  return reached;
}

// The simulated room: from a seed on the table top, a threshold between the table's own colour
// steps and the step to anything around it selects exactly the table's pixels that touch the seed
// (top and legs share a colour), measured against the simulator's per-pixel truth.
TEST(RegionGrowing, SelectsExactlyTheTableInASimulatedScan) {
  const test::SimulatedRoom room(1, 300, 600, false);
  const core::Dataset& d = room.dataset;
  const core::PanoramicMap& m = d.maps[0];
  auto classOf = [&](std::uint32_t pixel) { return room.classOfPixel(0, pixel); };
  int best = 0;
  const std::uint32_t seed = room.mostCentralPixel(0, "table", best);
  ASSERT_EQ(best, 49) << "no table pixel with a full 7x7 table window";
  // Truth: the table pixels 8-connected to the seed through table pixels.
  const std::set<std::uint32_t> truth = floodOf(m, seed, [&](std::uint32_t v) { return classOf(v) == "table"; });
  auto g = RegionGrowth::grow(d, 0, seed / m.cols, seed % m.cols, Similarity::Colour);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(pixelsOf(g.value(), 25.0), truth);
  EXPECT_GT(truth.size(), 200u);
}

// The share of the visible pixels of `instance` on map 0 that are 8-connected to `seed` through
// pixels of it: 1 when the surface is seen in one piece (nothing in front of it splits it).
double shareConnectedToSeed(const test::SimulatedRoom& room, std::uint32_t seed, std::uint32_t instance) {
  const core::PanoramicMap& m = room.dataset.maps[0];
  const std::set<std::uint32_t> reached =
      floodOf(m, seed, [&](std::uint32_t v) { return room.instanceOfPixel(0, v) == instance; });
  std::size_t visible = 0;
  for (std::uint32_t p = 0; p < m.pixelCount(); ++p) visible += room.instanceOfPixel(0, p) == instance;
  return static_cast<double>(reached.size()) / static_cast<double>(std::max<std::size_t>(1, visible));
}

// Neighbouring pixels of two surfaces with the same normal but far apart in depth (the table top
// and the floor seen past its edge, 0.74 m below) never join (issue 12: from the table top at 3
// degrees the growth took 26 k points of floor). From the middle of each horizontal surface seen
// in one piece with a full 7 x 7 window in view (the table top, a chair's seat), a normal growth
// at 3 to 5 degrees takes less than 1 % of anything else and at least 95 % of the surface's
// visible pixels (a seat at 3 degrees: 90 %): its outer rings too, whose plane fits would reach the
// side faces and bend over the edge by more than such a threshold per step without the
// edge-preserving windows (issue 12, before them: table top 87.6 / 90.5 / 91.9 %, chair 1's seat
// 86.3 / 91.5 / 92.2 % at 3 / 4 / 5 degrees).
TEST(RegionGrowing, NormalGrowthStopsAtDepthJumpsInASimulatedScan) {
  const test::SimulatedRoom room(1, 300, 600, true);
  const core::PanoramicMap& m = room.dataset.maps[0];
  auto built = RegionHierarchy::build(room.dataset, 0, Similarity::Normal);
  ASSERT_TRUE(built.ok());
  const auto hierarchy = std::make_shared<const RegionHierarchy>(std::move(built).value());
  std::vector<std::pair<std::string, std::uint32_t>> surfaces{{"table top", upwardFaces(room, "table 1").front()}};
  for (const std::string chair : {"chair 1", "chair 2", "chair 3"}) {
    surfaces.emplace_back(chair + " seat", upwardFaces(room, chair).front());
  }
  int judged = 0;
  for (const auto& [name, instance] : surfaces) {
    int around = 0;
    const std::uint32_t seed = room.mostCentralPixelOfInstance(0, instance, around);
    if (around < 49 || shareConnectedToSeed(room, seed, instance) < 0.99) continue;  // not fully in view
    auto g = RegionGrowth::grow(hierarchy, seed / m.cols, seed % m.cols);
    ASSERT_TRUE(g.ok()) << name;
    ++judged;
    for (double t : {3.0, 4.0, 5.0}) {
      const SurfaceShare share = shareOfSurface(room, g.value(), t, instance);
      EXPECT_LT(share.others, 0.01) << name << " at " << t << " degrees";
      EXPECT_GE(share.ofInterior, 0.95) << name << " at " << t << " degrees";
      // A seat at 3 degrees: the noise of its normals (2 to 4 degrees apart between neighbours
      // at this resolution) leaves 4.5 % of its interior out, edges or not.
      const bool isNoiseBound = t == 3.0 && name != "table top";
      EXPECT_GE(share.ofSurface, isNoiseBound ? 0.90 : 0.95) << name << " at " << t << " degrees";
    }
  }
  EXPECT_GE(judged, 2);
}
}  // namespace
}  // namespace pcan::selection

#include "segmentation/plane_detection.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <numbers>

#include "../selection/simulated_room.h"
#include "simulation/plane_recovery.h"
#include "simulation/scene.h"
#include "spatial/normal_estimation.h"

namespace pcan::segmentation {
namespace {

const selection::test::SimulatedRoom& room() {
  static const selection::test::SimulatedRoom r(3, 500, 1000, true);
  return r;
}


// A 7 x 5 x 2.6 m room holding two equal tables 1.4 m apart, their tops at one height; its south
// wall is two panels on either side of a full-height window slot 6 cm wide (a few point
// spacings), its north wall has an ordinary window. Scanned from two spots between the tables.
struct TwoTablesRoom {
  simulation::Scene scene;
  core::Dataset dataset;
  std::vector<std::uint32_t> instanceOfPoint;
  std::uint32_t tableTop[2] = {0, 0}, southWall = 0;

  TwoTablesRoom() {
    const simulation::SurfaceLook wall{"walls", "wall", {220, 220, 210}, 0.7f};
    const auto patch = [](Eigen::Vector3d origin, Eigen::Vector3d u, Eigen::Vector3d v, std::vector<simulation::Rect> areas,
                          std::vector<simulation::Rect> holes = {}) {
      return simulation::PlanarPatch{origin, u, v, std::move(areas), std::move(holes)};
    };
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
    scene.add({"floor", "floor", {150, 110, 80}, 0.45f}, patch({0, 0, 0}, x, y, {{0, 0, 7, 5}}));
    scene.add({"ceiling", "ceiling", {235, 235, 230}, 0.8f}, patch({0, 0, 2.6}, y, x, {{0, 0, 5, 7}}));
    // Normals u x v face the interior.
    southWall = scene.add(wall, patch({7, 0, 0}, -x, z, {{0, 0, 3.47, 2.6}, {3.53, 0, 7, 2.6}}));
    scene.add(wall, patch({0, 5, 0}, x, z, {{0, 0, 7, 2.6}}, {{2.5, 0.9, 4.5, 2.1}}));
    scene.add(wall, patch({0, 0, 0}, y, z, {{0, 0, 5, 2.6}}));
    scene.add(wall, patch({7, 5, 0}, -y, z, {{0, 0, 5, 2.6}}));
    for (int k = 0; k < 2; ++k) {
      const simulation::SurfaceLook table{"table " + std::to_string(k + 1), "table", {120, 72, 40}, 0.5f};
      const Eigen::Vector3d centre(2.0 + 3.0 * k, 2.5, 0.74);
      scene.addBox(table, centre, {0.8, 0.45, 0.02});
      tableTop[k] = static_cast<std::uint32_t>(scene.surfaces().size()) - 1;  // the +z face: the fifth of six
      for (double sx : {-0.72, 0.72}) {
        for (double sy : {-0.37, 0.37}) {
          scene.add(table, simulation::CylinderSurface{{centre.x() + sx, centre.y() + sy, 0}, z, 0.03, 0.72});
        }
      }
    }
    simulation::ScanSettings s;  // up to 30 degrees: the ceiling would hold most of the points
    s.rows = 300;
    s.cols = 1000;
    s.elevationMaxRad = 30.0 * std::numbers::pi / 180.0;
    auto sim = simulation::simulateScans(scene, {{{3.5, 1.3, 1.5}, 0.3}, {{3.5, 3.7, 1.5}, 2.0}}, s);
    instanceOfPoint = simulation::pointInstances(sim.value());
    dataset = std::move(sim.value().dataset);
    (void)spatial::estimateNormals(dataset, spatial::NormalOptions{});
  }
};

std::vector<simulation::PlaneRecovery> score(const PlaneDetection& d) {
  std::vector<simulation::PlaneFound> found;
  for (const DetectedPlane& p : d.planes) found.push_back({p.normal, p.inliers});
  return simulation::scorePlanes(room().scene, room().instanceOfPoint, found);
}

double worst(const std::vector<simulation::PlaneRecovery>& scores, double simulation::PlaneRecovery::*field) {
  double w = 1;
  for (const auto& s : scores) w = std::min(w, s.*field);
  return w;
}

// Issue 6's check: every planar surface of more than 1 % of the points, precision and recall at
// least 0.95 against the truth, normals within 1 degree.
// Issue 6's check: every planar surface of more than 1 % of the points, precision and recall at
// least 0.95 against the truth, normals within 1 degree.
TEST(PlaneDetection, RecoversEveryLargePlanarSurfaceOfTheSimulatedRoom) {
  auto d = detectPlanes(room().dataset.cloud, {});
  ASSERT_TRUE(d.ok()) << d.error().describe();
  const auto scores = score(d.value());
  ASSERT_GE(scores.size(), 6u);  // floor, ceiling, walls at least
  for (const auto& s : scores) {
    std::printf("%-10s %8zu points: precision %.4f recall %.4f normal %.3f deg\n", s.name.c_str(), s.truthPoints,
                s.precision, s.recall, s.angleDeg);
    EXPECT_GE(s.precision, 0.95) << s.name;
    EXPECT_GE(s.recall, 0.95) << s.name;
    EXPECT_LE(s.angleDeg, 1.0) << s.name;
  }
  std::printf("%zu planes, coverage %.3f, epsilon %.3f m\n", d.value().planes.size(), d.value().coverage(),
              d.value().epsilonM);
}

// Issue 12: coplanar surfaces apart stay apart. Two equal tables 1.4 m apart come out as two
// planes, each holding its own top and no point of the other's; the wall that a window slot of a
// few point spacings splits into two panels still comes out as one plane.
TEST(PlaneDetection, KeepsCoplanarSurfacesApartButMergesAcrossANarrowGap) {
  static const TwoTablesRoom r;
  auto d = detectPlanes(r.dataset.cloud, {});
  ASSERT_TRUE(d.ok()) << d.error().describe();
  std::vector<simulation::PlaneFound> found;
  for (const DetectedPlane& p : d.value().planes) found.push_back({p.normal, p.inliers});
  const auto scores = simulation::scorePlanes(r.scene, r.instanceOfPoint, found);
  for (const auto& s : scores) {
    std::printf("%3u %-8s %7zu points: precision %.4f recall %.4f\n", s.instance, s.name.c_str(), s.truthPoints,
                s.precision, s.recall);
    EXPECT_GE(s.precision, 0.95) << s.instance;
    EXPECT_GE(s.recall, 0.95) << s.instance;
  }
  const auto scored = [&](std::uint32_t instance) {
    return std::count_if(scores.begin(), scores.end(), [&](const auto& s) { return s.instance == instance; });
  };
  ASSERT_EQ(scored(r.tableTop[0]) + scored(r.tableTop[1]) + scored(r.southWall), 3) << "a surface under 1 %";
  // Per point: the plane holding most of one table's top holds none of the other's.
  for (int k = 0; k < 2; ++k) {
    const auto count = [&](const DetectedPlane& p, std::uint32_t instance) {
      return std::count_if(p.inliers.begin(), p.inliers.end(), [&](std::uint32_t i) { return r.instanceOfPoint[i] == instance; });
    };
    const auto best = std::max_element(d.value().planes.begin(), d.value().planes.end(), [&](const auto& a, const auto& b) {
      return count(a, r.tableTop[k]) < count(b, r.tableTop[k]);
    });
    EXPECT_EQ(count(*best, r.tableTop[1 - k]), 0) << "table " << k + 1;
  }
}

// Issue 12: every plane's normal faces the scanners, whatever the seed: it agrees with most of
// its points' oriented normals and with the true outward normal of the surface it mostly holds.
TEST(PlaneDetection, PlaneNormalsFaceTheScannersOnEverySeed) {
  const core::PointCloud& cloud = room().dataset.cloud;
  for (std::uint32_t seed : {1u, 2u, 3u, 4u}) {
    PlaneDetectionOptions o;
    o.randomSeed = seed;
    auto d = detectPlanes(cloud, {}, o);
    ASSERT_TRUE(d.ok()) << d.error().describe();
    for (std::size_t k = 0; k < d.value().planes.size(); ++k) {
      const DetectedPlane& p = d.value().planes[k];
      std::size_t facing = 0;
      std::map<std::uint32_t, std::size_t> instances;
      for (std::uint32_t i : p.inliers) {
        facing += p.normal.dot(Eigen::Vector3d(cloud.normals[i].x, cloud.normals[i].y, cloud.normals[i].z)) > 0;
        ++instances[room().instanceOfPoint[i]];
      }
      EXPECT_GT(2 * facing, p.inliers.size()) << "seed " << seed << " plane " << k;
      const auto mostly = std::max_element(instances.begin(), instances.end(),
                                           [](const auto& a, const auto& b) { return a.second < b.second; });
      ASSERT_GT(mostly->first, 0u);
      const auto& patch = std::get<simulation::PlanarPatch>(room().scene.surfaces()[mostly->first - 1].shape);
      EXPECT_GT(p.normal.dot(patch.u.cross(patch.v)), 0.99) << "seed " << seed << " plane " << k;
    }
  }
}

// The second method, CGAL's region growing, on every 20th point (its regions refit as they grow:
// the whole room takes six minutes). What it finds is as clean, but it splits the walls that
// windows and doors cut into pieces too small to keep: it recovers floor and ceiling, not all
// walls (docs/performance.md has the figures).
TEST(PlaneDetection, RegionGrowingFindsCleanPlanesButNotEveryWall) {
  PlaneDetectionOptions o;
  o.method = PlaneMethod::RegionGrowing;
  std::vector<std::uint32_t> subset;
  std::vector<std::uint32_t> instances = room().instanceOfPoint;
  for (std::uint32_t i = 0; i < instances.size(); ++i) {
    if (i % 20 == 0) {
      subset.push_back(i);
    } else {
      instances[i] = 0;  // not looked at: not scored
    }
  }
  auto d = detectPlanes(room().dataset.cloud, subset, o);
  ASSERT_TRUE(d.ok()) << d.error().describe();
  std::vector<simulation::PlaneFound> found;
  for (const DetectedPlane& p : d.value().planes) found.push_back({p.normal, p.inliers});
  for (const auto& s : simulation::scorePlanes(room().scene, instances, found)) {
    std::printf("%-10s %8zu points: precision %.4f recall %.4f\n", s.name.c_str(), s.truthPoints, s.precision, s.recall);
    if (s.recall > 0.05) {  // a plane that holds a real part of it (not a corner point)
      EXPECT_GE(s.precision, 0.95) << s.name;
    }
    if (s.name == "floor" || s.name == "ceiling") {
      EXPECT_GE(s.recall, 0.95) << s.name;
    }
  }
}

// CGAL's answer as it is (the thesis's defaults: epsilon and cluster epsilon 10 cm here) against
// the simulator's truth: it finds every large plane, but its normals are up to 3 degrees off and
// its 10 cm band takes the feet of the furniture into the floor and the walls (precision down to
// 0.95 here, measured 0.970). The refinement is what brings every plane to 0.99 in precision and
// recall with its normal within 0.05 degrees; for no plane may its precision be worse than CGAL's
// by more than two points in a thousand (a tighter band leaves the wall's noise tail out).
TEST(PlaneDetection, RefinementImprovesOnCgalAsItIs) {
  PlaneDetectionOptions raw;
  raw.refine = false;
  auto plain = detectPlanes(room().dataset.cloud, {}, raw);
  auto refined = detectPlanes(room().dataset.cloud, {});
  ASSERT_TRUE(plain.ok() && refined.ok());
  const auto a = score(plain.value()), b = score(refined.value());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    std::printf("%-10s CGAL precision %.4f recall %.4f normal %.3f deg; refined %.4f %.4f %.3f deg\n",
                a[k].name.c_str(), a[k].precision, a[k].recall, a[k].angleDeg, b[k].precision, b[k].recall,
                b[k].angleDeg);
    EXPECT_GE(a[k].precision, 0.95) << a[k].name;
    EXPECT_GE(a[k].recall, 0.98) << a[k].name;
    EXPECT_LE(a[k].angleDeg, 3.0) << a[k].name;
    EXPECT_GE(b[k].precision, 0.99) << b[k].name;
    EXPECT_GE(b[k].recall, 0.99) << b[k].name;
    EXPECT_LE(b[k].angleDeg, 0.05) << b[k].name;
    EXPECT_GE(b[k].precision, a[k].precision - 0.002) << b[k].name;
  }
  std::printf("CGAL as it is: worst precision %.4f, worst recall %.4f, coverage %.3f\n",
              worst(a, &simulation::PlaneRecovery::precision), worst(a, &simulation::PlaneRecovery::recall),
              plain.value().coverage());
}

// Deterministic for a seed; a subset is honoured; bad parameters and no normals are refused.
TEST(PlaneDetection, SubsetsSeedsAndBadInput) {
  const core::PointCloud& cloud = room().dataset.cloud;
  std::vector<std::uint32_t> half;
  for (std::uint32_t i = 0; i < cloud.pointCount(); i += 2) half.push_back(i);
  auto a = detectPlanes(cloud, half), b = detectPlanes(cloud, half);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.value().considered, half.size());
  ASSERT_EQ(a.value().planes.size(), b.value().planes.size());
  for (std::size_t k = 0; k < a.value().planes.size(); ++k) {
    EXPECT_EQ(a.value().planes[k].inliers, b.value().planes[k].inliers);
    for (std::uint32_t i : a.value().planes[k].inliers) ASSERT_EQ(i % 2, 0u);
  }
  PlaneDetectionOptions bad;
  bad.epsilonM = -1;
  EXPECT_FALSE(detectPlanes(cloud, {}, bad).ok());
  core::PointCloud bare;
  bare.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_FALSE(detectPlanes(bare, {}).ok());
  const std::vector<std::uint32_t> outside{static_cast<std::uint32_t>(cloud.pointCount())};
  EXPECT_FALSE(detectPlanes(cloud, outside).ok());
}

// A cancel asked for while RANSAC runs ends the detection with a Cancelled error (how soon is
// bench_segmentation's BM_PlaneDetectionCancelLatency: docs/performance.md).
TEST(PlaneDetection, CancelEndsItWithACancelledError) {
  struct CancelEarly : core::ProgressSink {
    bool asked = false;
    void report(double fraction, std::string_view) override { asked = asked || fraction > 0.05; }
    [[nodiscard]] bool isCancelRequested() const override { return asked; }
  } sink;
  auto d = detectPlanes(room().dataset.cloud, {}, {}, &sink);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, core::ErrorCode::Cancelled);
  EXPECT_TRUE(sink.asked);
}

}  // namespace
}  // namespace pcan::segmentation

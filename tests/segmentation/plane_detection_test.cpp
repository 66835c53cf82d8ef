#include "segmentation/plane_detection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

#include "../selection/simulated_room.h"
#include "simulation/plane_recovery.h"

namespace pcan::segmentation {
namespace {

const selection::test::SimulatedRoom& room() {
  static const selection::test::SimulatedRoom r(3, 500, 1000, true);
  return r;
}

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

// CGAL's answer as it is (the thesis's defaults: epsilon and cluster epsilon 10 cm here) takes
// the feet of the furniture into the floor; the refinement is what reaches 0.95 everywhere.
TEST(PlaneDetection, RefinementImprovesOnCgalAsItIs) {
  PlaneDetectionOptions raw;
  raw.refine = false;
  auto plain = detectPlanes(room().dataset.cloud, {}, raw);
  auto refined = detectPlanes(room().dataset.cloud, {});
  ASSERT_TRUE(plain.ok() && refined.ok());
  const auto a = score(plain.value()), b = score(refined.value());
  std::printf("CGAL as it is: worst precision %.4f, worst recall %.4f, coverage %.3f\n",
              worst(a, &simulation::PlaneRecovery::precision), worst(a, &simulation::PlaneRecovery::recall),
              plain.value().coverage());
  EXPECT_GT(worst(b, &simulation::PlaneRecovery::precision), worst(a, &simulation::PlaneRecovery::precision));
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

// A cancel asked for while RANSAC runs ends the detection with a Cancelled error (the delay is
// measured and reported, not asserted: docs/performance.md).
TEST(PlaneDetection, CancelEndsItWithACancelledError) {
  struct CancelEarly : core::ProgressSink {
    std::chrono::steady_clock::time_point askedAt{};
    bool asked = false;
    void report(double fraction, std::string_view) override {
      if (!asked && fraction > 0.05) {
        asked = true;
        askedAt = std::chrono::steady_clock::now();
      }
    }
    [[nodiscard]] bool isCancelRequested() const override { return asked; }
  } sink;
  auto d = detectPlanes(room().dataset.cloud, {}, {}, &sink);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().code, core::ErrorCode::Cancelled);
  ASSERT_TRUE(sink.asked);
  std::printf("cancelled %.1f ms after the request\n",
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sink.askedAt).count());
}

}  // namespace
}  // namespace pcan::segmentation

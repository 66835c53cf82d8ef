#include "segmentation/plane_detection.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>

#include "../selection/simulated_room.h"

namespace pcan::segmentation {
namespace {

const selection::test::SimulatedRoom& room() {
  static const selection::test::SimulatedRoom r(3, 500, 1000, true);
  return r;
}

struct PlaneScore {
  std::uint32_t instance;
  std::string name;
  std::size_t truth = 0;
  double precision = 0, recall = 0, angleDeg = 180;
};

// For every planar surface of the truth with more than 1 % of the points: the detected plane that
// holds most of it, its precision and recall, and the angle between their normals.
std::vector<PlaneScore> score(const PlaneDetection& d) {
  const auto& r = room();
  std::map<std::uint32_t, std::size_t> sizes;
  for (std::uint32_t inst : r.instanceOfPoint) ++sizes[inst];
  std::vector<PlaneScore> out;
  const std::size_t n = r.instanceOfPoint.size();
  for (const auto& [instance, size] : sizes) {
    const simulation::SceneSurface& s = r.scene.surfaces()[instance - 1];
    const auto* patch = std::get_if<simulation::PlanarPatch>(&s.shape);
    if (!patch || size * 100 <= n) continue;
    PlaneScore best{instance, s.objectName + " / " + s.className, size};
    for (const DetectedPlane& p : d.planes) {
      std::size_t hits = 0;
      for (std::uint32_t i : p.inliers) hits += r.instanceOfPoint[i] == instance;
      const double recall = static_cast<double>(hits) / static_cast<double>(size);
      if (recall <= best.recall) continue;
      best.recall = recall;
      best.precision = static_cast<double>(hits) / static_cast<double>(p.inliers.size());
      const Eigen::Vector3d truthNormal = patch->u.cross(patch->v).normalized();
      best.angleDeg = std::acos(std::min(1.0, std::abs(truthNormal.dot(p.normal)))) * 180 / std::numbers::pi;
    }
    out.push_back(best);
  }
  return out;
}

double worst(const std::vector<PlaneScore>& scores, double PlaneScore::*field) {
  double w = 1;
  for (const PlaneScore& s : scores) w = std::min(w, s.*field);
  return w;
}

// CGAL's answer as it is (the thesis's defaults: epsilon and cluster epsilon 10 cm here) takes
// the feet of the furniture into the floor; the refinement is what reaches 0.95.
TEST(PlaneDetection, RefinementImprovesOnCgalAsItIs) {
  PlaneDetectionOptions raw;
  raw.refine = false;
  auto plain = detectPlanes(room().dataset.cloud, {}, raw);
  auto refined = detectPlanes(room().dataset.cloud, {});
  ASSERT_TRUE(plain.ok() && refined.ok());
  const auto a = score(plain.value()), b = score(refined.value());
  std::printf("CGAL as it is: worst precision %.4f, worst recall %.4f, coverage %.3f\n", worst(a, &PlaneScore::precision),
              worst(a, &PlaneScore::recall), plain.value().coverage());
  EXPECT_GT(worst(b, &PlaneScore::precision), worst(a, &PlaneScore::precision));
}

TEST(PlaneDetection, RecoversEveryLargePlanarSurfaceOfTheSimulatedRoom) {
  auto d = detectPlanes(room().dataset.cloud, {});
  ASSERT_TRUE(d.ok()) << d.error().describe();
  const auto scores = score(d.value());
  ASSERT_GE(scores.size(), 6u);  // floor, ceiling, walls at least
  for (const PlaneScore& s : scores) {
    std::printf("%-28s %8zu points: precision %.4f recall %.4f normal %.3f deg\n", s.name.c_str(), s.truth,
                s.precision, s.recall, s.angleDeg);
  }
  std::printf("%zu planes, coverage %.3f, epsilon %.3f m\n", d.value().planes.size(), d.value().coverage(),
              d.value().epsilonM);
  for (const PlaneScore& s : scores) {
    EXPECT_GE(s.precision, 0.95) << s.name;
    EXPECT_GE(s.recall, 0.95) << s.name;
    EXPECT_LE(s.angleDeg, 1.0) << s.name;
  }
}

}  // namespace
}  // namespace pcan::segmentation

// Normals against independent truth: the simulator's analytic surfaces (per primitive type and
// orientation), a dense noisy plane, closed spheres for propagation, and a real scan's walls
// against a plane fitted in the test.
#include "simulation/normal_accuracy.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "io/ply/ply_reader.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "spatial/normal_estimation.h"
#include "spatial/normal_orientation.h"
#include "support/test_support.h"

namespace pcan::spatial {
namespace {

using simulation::NormalAccuracy;

struct SimulatedRoom {
  simulation::Scene scene;
  simulation::Truth truth;
  simulation::SimulatedScans scans;
};

SimulatedRoom simulateRoom() {
  simulation::ScanSettings settings;
  settings.rows = 500;
  settings.cols = 1000;
  const auto poses = simulation::furnishedRoomScanners(2, 1);
  SimulatedRoom room{simulation::makeFurnishedRoom(1), {}, {}};
  auto r = simulation::simulateScans(room.scene, poses, settings);
  EXPECT_TRUE(r.ok());
  room.scans = std::move(r.value());
  std::vector<simulation::TruthScan> files(2);  // names do not matter here
  room.truth = simulation::describeTruth(room.scene, poses, settings, files);
  return room;
}

const SimulatedRoom& room() {
  static const SimulatedRoom r = simulateRoom();
  return r;
}

NormalAccuracy estimateAndEvaluate(bool keepScanners, const NormalOptions& options, NormalReport* report = nullptr) {
  core::Dataset d;
  const core::Dataset& scans = room().scans.dataset;
  d.cloud.origin = scans.cloud.origin;
  d.cloud.positions = scans.cloud.positions;
  if (keepScanners) {
    d.cloud.scanIndex = scans.cloud.scanIndex;
    d.cloud.row = scans.cloud.row;
    d.cloud.col = scans.cloud.col;
    d.maps = scans.maps;
  }
  auto r = estimateNormals(d, options);
  EXPECT_TRUE(r.ok());
  if (report && r.ok()) *report = r.value();
  return simulation::evaluateNormals(scans.cloud, d.cloud.normals, room().truth, room().scans.pixelInstances);
}

// Median angular error bounds per primitive type at this test's resolution (500 x 1000 pixels:
// about 1 cm between pixels at 2 m). The rings' tubes (2.5 and 6 cm radius) are only a few pixels
// across here, so their bound is loose; docs/performance.md has the full-resolution figures.
double medianBoundDeg(const std::string& type) {
  if (type == "plane") return 4.0;
  if (type == "torus") return 30.0;
  return 6.0;
}

void expectAccurate(const NormalAccuracy& a, double flipped) {
  EXPECT_LT(a.all.medianDeg, 4.0);
  EXPECT_LT(a.all.p90Deg, 12.0);
  EXPECT_LT(a.all.wronglyFlipped, flipped);
  for (const auto& s : a.byPrimitive) {
    EXPECT_GT(s.points, 300u) << s.name;
    EXPECT_LT(s.medianDeg, medianBoundDeg(s.name)) << s.name;
  }
  EXPECT_EQ(a.byPrimitive.size(), 5u);
}

TEST(NormalAccuracy, ScansOnTheirGridAreAccurateAndFaceTheirScanners) {
  NormalReport report;
  const NormalAccuracy a = estimateAndEvaluate(true, {}, &report);
  EXPECT_EQ(report.neighbourhood, NeighbourhoodKind::ScanGrid);
  EXPECT_EQ(report.orientation, OrientationKind::TowardScanners);
  EXPECT_NEAR(report.noiseEstimateM, 0.003, 0.0015);  // sigma = 3 mm along the beam
  expectAccurate(a, 0.005);
}

TEST(NormalAccuracy, ScansThroughTheTreeAreAccurateToo) {
  NormalOptions o;
  o.useScanGrid = false;
  NormalReport report;
  const NormalAccuracy a = estimateAndEvaluate(true, o, &report);
  EXPECT_EQ(report.neighbourhood, NeighbourhoodKind::KNearest);
  expectAccurate(a, 0.005);
}

TEST(NormalAccuracy, UnorderedPointsArePropagatedConsistently) {
  NormalReport report;
  const NormalAccuracy a = estimateAndEvaluate(false, {}, &report);
  EXPECT_EQ(report.orientation, OrientationKind::Propagated);
  EXPECT_GE(report.components, 1u);
  expectAccurate(a, 0.03);
}

// The density guard: 16 nearest neighbours of a dense noisy plane span little more than the noise;
// the automatic floor keeps the neighbourhood wide enough.
TEST(NormalAccuracy, TheRadiusFloorKeepsDenseNoisyCloudsAccurate) {
  std::mt19937 rng(17);  // seed 17
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::normal_distribution<float> noise(0.0f, 0.003f);
  core::Dataset d;
  for (int i = 0; i < 200000; ++i) d.cloud.positions.push_back({u(rng), u(rng), noise(rng)});
  auto medianError = [&](std::optional<double> floor) {
    NormalOptions o;
    o.minimumRadius = floor;
    o.viewpoint = Eigen::Vector3d(0, 0, 5);
    EXPECT_TRUE(estimateNormals(d, o).ok());
    std::vector<double> deg;
    for (std::size_t i = 0; i < d.cloud.pointCount(); i += 7) {
      deg.push_back(std::acos(std::min(1.0f, std::abs(d.cloud.normals[i].z))) * 180 / std::numbers::pi);
    }
    std::nth_element(deg.begin(), deg.begin() + static_cast<std::ptrdiff_t>(deg.size() / 2), deg.end());
    return deg[deg.size() / 2];
  };
  const double plain = medianError(0.0), guarded = medianError(std::nullopt);
  EXPECT_GT(plain, 8.0);  // the degradation the floor exists for
  EXPECT_LT(guarded, plain / 2);
}

TEST(NormalAccuracy, RadiusNeighbourhoodsFitPlanes) {
  std::mt19937 rng(3);  // seed 3
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  core::Dataset d;
  for (int i = 0; i < 20000; ++i) {
    const float x = u(rng), y = u(rng);
    d.cloud.positions.push_back({x, y, 0.5f * x});  // normal (-1, 0, 2) / sqrt(5)
  }
  NormalOptions o;
  o.radius = 0.05;
  o.viewpoint = Eigen::Vector3d(0, 0, 10);
  auto r = estimateNormals(d, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().neighbourhood, NeighbourhoodKind::Radius);
  const Eigen::Vector3f truth = Eigen::Vector3f(-1, 0, 2).normalized();
  for (std::size_t i = 0; i < d.cloud.pointCount(); ++i) {
    const core::Vec3f& n = d.cloud.normals[i];
    ASSERT_GT(Eigen::Vector3f(n.x, n.y, n.z).dot(truth), 0.9999f) << i;
  }
}

// Two closed spheres far apart: two parts, each oriented consistently (lowest point up: inward).
TEST(NormalOrientation, PropagationMakesEachClosedSurfaceConsistent) {
  std::mt19937 rng(8);  // seed 8
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::bernoulli_distribution coin(0.5);
  core::PointCloud cloud;
  for (int i = 0; i < 40000; ++i) {
    Eigen::Vector3f v = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3f centre = i % 2 ? Eigen::Vector3f(10, 0, 0) : Eigen::Vector3f::Zero();
    const Eigen::Vector3f p = centre + v;
    cloud.positions.push_back({p.x(), p.y(), p.z()});
    const float sign = coin(rng) ? 1.0f : -1.0f;  // scrambled signs
    cloud.normals.push_back({sign * v.x(), sign * v.y(), sign * v.z()});
  }
  const KdTree tree(cloud);
  auto r = orientNormalsByPropagation(cloud, tree);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().components, 2u);
  for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
    const core::Vec3f& p = cloud.positions[i];
    const Eigen::Vector3f outward = Eigen::Vector3f(p.x - (i % 2 ? 10.0f : 0.0f), p.y, p.z).normalized();
    ASSERT_LT(Eigen::Vector3f(cloud.normals[i].x, cloud.normals[i].y, cloud.normals[i].z).dot(outward), 0) << i;
  }
}

// A real indoor scan (Open3D's fragment, see PROVENANCE.md): its dominant plane, found by a RANSAC
// written here, and our normals on that plane's inliers.
TEST(NormalAccuracy, RealScanWallsAgreeWithAPlaneFit) {
  PCAN_REQUIRE_SHARED_DATA();
  auto r = io::readPly(test::sharedData("ply/open3d-frag115-binary-le-mesh-normals-rgb.ply"));
  ASSERT_TRUE(r.ok()) << r.error().describe();
  core::Dataset& d = r.value();
  const core::PointCloud& c = d.cloud;
  std::mt19937 rng(1);  // seed 1
  std::uniform_int_distribution<std::size_t> pick(0, c.pointCount() - 1);
  auto at = [&](std::size_t i) { return Eigen::Vector3d(c.positions[i].x, c.positions[i].y, c.positions[i].z); };
  Eigen::Vector3d bestNormal = Eigen::Vector3d::UnitZ();
  double bestD = 0;
  std::size_t bestCount = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a = at(pick(rng)), b = at(pick(rng)), e = at(pick(rng));
    const Eigen::Vector3d n = (b - a).cross(e - a);
    if (n.norm() < 1e-9) continue;
    const Eigen::Vector3d unit = n.normalized();
    std::size_t count = 0;
    for (std::size_t i = 0; i < c.pointCount(); i += 5) count += std::abs(unit.dot(at(i) - a)) < 0.01;
    if (count > bestCount) {
      bestCount = count;
      bestNormal = unit;
      bestD = -unit.dot(a);
    }
  }
  ASSERT_GT(bestCount * 5, c.pointCount() / 10);  // a real wall or floor: a tenth of the points
  NormalOptions o;
  o.propagateOrientation = false;
  ASSERT_TRUE(estimateNormals(d, o).ok());
  std::vector<double> deg;
  for (std::size_t i = 0; i < c.pointCount(); ++i) {
    if (std::abs(bestNormal.dot(at(i)) + bestD) > 0.005) continue;
    const Eigen::Vector3d n(c.normals[i].x, c.normals[i].y, c.normals[i].z);
    deg.push_back(std::acos(std::min(1.0, std::abs(n.dot(bestNormal)))) * 180 / std::numbers::pi);
  }
  std::nth_element(deg.begin(), deg.begin() + static_cast<std::ptrdiff_t>(deg.size() / 2), deg.end());
  EXPECT_LT(deg[deg.size() / 2], 3.0) << deg.size() << " inliers";
}

}  // namespace
}  // namespace pcan::spatial

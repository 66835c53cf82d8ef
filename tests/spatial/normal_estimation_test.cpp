#include "spatial/normal_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "io/ptx/ptx_reader.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "spatial/octree.h"
#include "support/test_support.h"

namespace pcan::spatial {
namespace {

double angleDeg(const core::Vec3f& n, const Eigen::Vector3d& truth) {
  const double c = Eigen::Vector3d(n.x, n.y, n.z).normalized().dot(truth.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

TEST(NormalEstimation, TiltedPlaneGivesItsNormalTowardTheViewpoint) {
  std::mt19937 rng(5);  // seed 5
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  const Eigen::Vector3d truth = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  core::Dataset d;
  for (int i = 0; i < 20000; ++i) {
    const float x = u(rng), y = u(rng);
    const float z = static_cast<float>(-(truth.x() * x + truth.y() * y) / truth.z()) + noise(rng);
    d.cloud.positions.push_back({x, y, z});
  }
  KdTree tree(d.cloud);
  NormalOptions options;
  options.viewpoint = Eigen::Vector3d(0, 0, 10);
  ASSERT_TRUE(estimateNormals(d, tree, options).ok());
  double worst = 0;
  for (std::size_t i = 0; i < d.cloud.pointCount(); ++i) {
    worst = std::max(worst, angleDeg(d.cloud.normals[i], truth));
    EXPECT_LT(d.cloud.curvature[i], 0.01f);
  }
  EXPECT_LT(worst, 5.0);
}

TEST(NormalEstimation, SphereSeenFromItsCentreGetsInwardRadialNormals) {
  std::mt19937 rng(9);  // seed 9
  std::normal_distribution<float> g(0.0f, 1.0f);
  core::Dataset d;
  for (int i = 0; i < 40000; ++i) {
    Eigen::Vector3f v(g(rng), g(rng), g(rng));
    v.normalize();
    d.cloud.positions.push_back({v.x(), v.y(), v.z()});
  }
  KdTree tree(d.cloud);
  NormalOptions options;
  options.viewpoint = Eigen::Vector3d::Zero();
  ASSERT_TRUE(estimateNormals(d, tree, options).ok());
  double sum = 0;
  for (std::size_t i = 0; i < d.cloud.pointCount(); ++i) {
    const auto& p = d.cloud.positions[i];
    const double a = angleDeg(d.cloud.normals[i], -Eigen::Vector3d(p.x, p.y, p.z));
    EXPECT_LT(a, 10.0) << i;
    sum += a;
  }
  EXPECT_LT(sum / static_cast<double>(d.cloud.pointCount()), 1.0);
}

// The bundled two-scan room (samples/make_two_scan_room.py): floor z = 0, walls x = +-3, y = +-2.5,
// scanners inside. Normals oriented toward each point's own scanner must point into the room.
TEST(NormalEstimation, ScansOrientTowardTheirScanners) {
  auto r = io::readPtx({PCAN_SAMPLE_PTX});
  ASSERT_TRUE(r.ok());
  core::Dataset& d = r.value();
  KdTree tree(d.cloud);
  ASSERT_TRUE(estimateNormals(d, tree).ok());
  std::size_t floor = 0, floorGood = 0, flipped = 0, wall = 0, wallGood = 0;
  for (std::size_t i = 0; i < d.cloud.pointCount(); ++i) {
    const Eigen::Vector3d p = d.cloud.globalPosition(i);
    const auto& n = d.cloud.normals[i];
    if (std::abs(p.z()) < 0.01 && std::abs(p.x()) < 2.7 && std::abs(p.y()) < 2.2) {
      ++floor;
      floorGood += angleDeg(n, Eigen::Vector3d::UnitZ()) < 10.0;
      flipped += n.z < 0;
    }
    if (std::abs(p.x() - 3.0) < 0.01 && std::abs(p.y()) < 2.2 && p.z() > 0.3 && p.z() < 2.3) {
      ++wall;
      wallGood += angleDeg(n, -Eigen::Vector3d::UnitX()) < 10.0;
      flipped += n.x > 0;
    }
  }
  ASSERT_GT(floor, 500u);
  ASSERT_GT(wall, 300u);
  EXPECT_GT(static_cast<double>(floorGood) / static_cast<double>(floor), 0.95);
  EXPECT_GT(static_cast<double>(wallGood) / static_cast<double>(wall), 0.95);
  EXPECT_LT(static_cast<double>(flipped) / static_cast<double>(floor + wall), 0.005);
}

class CancelNow final : public core::ProgressSink {
 public:
  void report(double, std::string_view) override {}
  bool isCancelRequested() const override { return true; }
};

TEST(NormalEstimation, CancelLeavesTheCloudUnchanged) {
  core::Dataset d;
  d.cloud = test::makeRandomCloud(200000, 4, false);
  KdTree tree(d.cloud);
  CancelNow sink;
  NormalOptions options;
  options.progress = &sink;
  const auto s = estimateNormals(d, tree, options);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, core::ErrorCode::Cancelled);
  EXPECT_FALSE(d.cloud.hasNormals());
}

// Scan, row and col that name no map (a PLY written from scans, a mismatched map list) are not
// trusted: the tree and propagation take over instead of reading outside the maps.
TEST(NormalEstimation, ScanColumnsWithoutTheirMapsFallBackToTheTree) {
  core::Dataset d;
  d.cloud = test::makeRandomCloud(5000, 12, false);
  d.cloud.scanIndex.assign(d.cloud.pointCount(), 3);
  d.cloud.row.assign(d.cloud.pointCount(), 7);
  d.cloud.col.assign(d.cloud.pointCount(), 9);
  d.maps.resize(1);
  d.maps[0].rows = d.maps[0].cols = 2;
  d.maps[0].allocatePixels();
  auto r = estimateNormals(d);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().neighbourhood, NeighbourhoodKind::KNearest);
  EXPECT_EQ(r.value().orientation, OrientationKind::Propagated);
  EXPECT_EQ(d.cloud.normals.size(), 5000u);
}

// The curvature the document estimates for a file with normals but none (issue 16: over the octree,
// without the k-d tree's copy of the positions) is the one estimateNormals gives the same points:
// the same neighbourhoods, found by another index, given the same noise floor (each estimates the
// noise from a sample of its own). Only balls of the noise floor beyond 64 points,
// thinned to 64 in the order each index finds them, and ties at the k-th place hold other points,
// so there it is close.
TEST(NormalEstimation, CurvatureOverTheOctreeIsTheTreesCurvature) {
  simulation::ScanSettings settings;
  settings.rows = 300;
  settings.cols = 600;
  auto scans = simulation::simulateScans(simulation::makeFurnishedRoom(1), simulation::furnishedRoomScanners(2, 1),
                                         settings);
  ASSERT_TRUE(scans.ok());
  core::Dataset unstructured;  // positions only, as a PLY of another program gives them
  unstructured.cloud.positions = scans.value().dataset.cloud.positions;
  NormalOptions o;
  o.propagateOrientation = false;
  auto report = estimateNormals(unstructured, o);
  ASSERT_TRUE(report.ok());
  const core::PointCloud& c = unstructured.cloud;
  const Octree octree(c);
  o.minimumRadius = report.value().minimumRadiusM;  // its noise sample is of other points
  auto curvature = estimateCurvature(c, octree, o);
  ASSERT_TRUE(curvature.ok()) << curvature.error().describe();
  ASSERT_EQ(curvature.value().size(), c.pointCount());
  const auto floor = static_cast<float>(report.value().minimumRadiusM);
  ASSERT_GT(floor, 0);
  std::size_t thinned = 0, thinnedClose = 0, unthinnedSame = 0;
  std::vector<Neighbour> ball;
  for (std::uint32_t i = 0; i < c.pointCount(); ++i) {
    const double d = std::abs(double{curvature.value()[i]} - c.curvature[i]);
    const Eigen::Vector3f p(c.positions[i].x, c.positions[i].y, c.positions[i].z);
    const auto near = octree.knn(p, 16);
    octree.radius(p, floor, ball, false);
    if (near.back().squaredDistanceM2 <= floor * floor && ball.size() > 64) {
      ++thinned;
      thinnedClose += d <= 0.06;
    } else {
      unthinnedSame += d <= 1e-6;
      EXPECT_LE(d, 0.03) << "point " << i << ": " << curvature.value()[i] << " against " << c.curvature[i];
    }
  }
  // Ties at the 16th place (the grid's equal spacings) may take another of the equally near points.
  EXPECT_GE(static_cast<double>(unthinnedSame), 0.9999 * static_cast<double>(c.pointCount() - thinned));
  EXPECT_GE(static_cast<double>(thinnedClose), 0.999 * static_cast<double>(thinned));
  std::printf("%zu points, %zu in thinned balls\n", c.pointCount(), thinned);
}

// The same where the octree's chunks (of 262 144 points) meet, and for scattered points whose k
// nearest lie beyond any chunk's margin (fitted again from the octree's own queries): a dense
// plane of 400 000 points, 300 points scattered over a 100 m box, no noise floor.
TEST(NormalEstimation, CurvatureOverTheOctreeHoldsAcrossChunksAndForScatteredPoints) {
  core::Dataset d;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 400000; ++i) d.cloud.positions.push_back({20 * u(rng), 20 * u(rng), 0.002f * u(rng)});
  for (int i = 0; i < 300; ++i) d.cloud.positions.push_back({100 * u(rng), 100 * u(rng), 100 * u(rng)});
  NormalOptions o;
  o.propagateOrientation = false;
  o.minimumRadius = 0;
  ASSERT_TRUE(estimateNormals(d, o).ok());
  const Octree octree(d.cloud);
  auto curvature = estimateCurvature(d.cloud, octree, o);
  ASSERT_TRUE(curvature.ok());
  std::size_t same = 0;
  for (std::size_t i = 0; i < d.cloud.pointCount(); ++i) {
    const double diff = std::abs(double{curvature.value()[i]} - d.cloud.curvature[i]);
    same += diff <= 1e-6;
    if (i >= 400000) {  // no ties out there
      EXPECT_LE(diff, 1e-6) << "scattered point " << i;
    }
  }
  EXPECT_GE(static_cast<double>(same), 0.9999 * static_cast<double>(d.cloud.pointCount()));
}

TEST(NormalEstimation, RejectsTooFewNeighbours) {
  core::Dataset d;
  d.cloud.positions = {{0, 0, 0}};
  KdTree tree(d.cloud);
  NormalOptions options;
  options.neighbourCount = 2;
  EXPECT_EQ(estimateNormals(d, tree, options).error().message, "normals need at least 3 neighbours, got 2");
}

}  // namespace
}  // namespace pcan::spatial

// Normals per planar surface against the simulator's truth (issue 12): every plane with over 1 %
// of the points, all of its points, edges included. That holds the ceiling straight above the
// scanners, where a row's pixels meet at one spot and a fixed pixel window used to hold a sliver of
// nearly collinear points, and walls facing a scanner, whose windows spanned too little for the
// range noise along their normal (wall 5 at 500 x 1000: 96.6-96.9 % within 10 degrees).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "simulation/normal_accuracy.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "simulation/truth_files.h"
#include "spatial/normal_estimation.h"

namespace pcan::spatial {
namespace {

struct SurfaceCase {
  std::uint64_t seed;
  std::uint32_t rows, cols;
};

std::string caseName(const SurfaceCase& c) {
  return "seed " + std::to_string(c.seed) + ", " + std::to_string(c.rows) + " x " + std::to_string(c.cols);
}

struct Evaluated {
  simulation::Truth truth;
  std::size_t pointCount = 0;
  std::vector<simulation::SurfaceNormalStats> surfaces;
};

Evaluated simulateAndEvaluate(const SurfaceCase& c) {
  simulation::ScanSettings settings;
  settings.rows = c.rows;
  settings.cols = c.cols;
  settings.seed = c.seed;
  const simulation::Scene scene = simulation::makeFurnishedRoom(c.seed);
  const auto poses = simulation::furnishedRoomScanners(3, c.seed);  // as `pcannotate simulate`
  auto scans = simulation::simulateScans(scene, poses, settings);
  EXPECT_TRUE(scans.ok());
  std::vector<simulation::TruthScan> files(poses.size());
  Evaluated e{simulation::describeTruth(scene, poses, settings, files), 0, {}};
  simulation::SimulatedScans& s = scans.value();
  auto r = estimateNormals(s.dataset);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.value().neighbourhood, NeighbourhoodKind::ScanGrid);
  const core::PointCloud& cloud = s.dataset.cloud;
  e.pointCount = cloud.pointCount();
  e.surfaces = simulation::evaluateNormalsBySurface(cloud, cloud.normals, e.truth, s.pixelInstances);
  return e;
}

class SurfaceNormals : public testing::TestWithParam<SurfaceCase> {};

// Issue 12's bound on all of each surface's points, its edges included: the wall corners, the
// floor and ceiling, windows, the door and the furniture in front.
TEST_P(SurfaceNormals, EveryLargePlaneHasFewWrongNormalsTheCeilingAboveTheScannersIncluded) {
  const Evaluated e = simulateAndEvaluate(GetParam());
  std::size_t checked = 0;
  for (const simulation::SurfaceNormalStats& s : e.surfaces) {
    const simulation::TruthInstance* t = e.truth.find(s.instance);
    if (t->primitive.type != core::PrimitiveType::Plane || s.points * 100 <= e.pointCount) continue;
    ++checked;
    const std::string what = t->objectName + " (instance " + std::to_string(s.instance) + "), " +
                             caseName(GetParam()) + ": " + std::to_string(s.points) + " points";
    EXPECT_GE(s.within10Deg, 0.97) << what;
    EXPECT_LT(s.beyond60Deg, 0.005) << what;
  }
  EXPECT_GE(checked, 8u);  // floor, ceiling, six walls
}

INSTANTIATE_TEST_SUITE_P(ThreeSeedsTwoGrids, SurfaceNormals,
                         testing::Values(SurfaceCase{1, 300, 600}, SurfaceCase{7, 300, 600}, SurfaceCase{11, 300, 600},
                                         SurfaceCase{1, 500, 1000}, SurfaceCase{7, 500, 1000},
                                         SurfaceCase{11, 500, 1000}),
                         [](const testing::TestParamInfo<SurfaceCase>& p) {
                           return "seed" + std::to_string(p.param.seed) + "_" + std::to_string(p.param.rows) + "x" +
                                  std::to_string(p.param.cols);
                         });

}  // namespace
}  // namespace pcan::spatial

// Normals per planar surface against the simulator's truth (issue 12): every plane with over 1 %
// of the points, the ceiling straight above the scanners included, where a row's pixels meet at
// one spot and a fixed pixel window used to hold a sliver of nearly collinear points.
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
  std::vector<simulation::SurfaceNormalStats> all, interior;
};

// Points none of whose pixels within `reach` in its scan's truth image belong to another surface
// or none: the edges, where every plane fit bends whatever its neighbourhood, left out.
core::PointCloud interiorPoints(const simulation::SimulatedScans& s, const simulation::Truth& truth, int reach) {
  const core::PointCloud& c = s.dataset.cloud;
  core::PointCloud out;
  out.origin = c.origin;
  for (std::size_t i = 0; i < c.pointCount(); ++i) {
    const simulation::TruthScan& ts = truth.scans[c.scanIndex[i]];
    const auto& ids = s.pixelInstances[c.scanIndex[i]];
    const auto r = static_cast<int>(c.row[i]), col = static_cast<int>(c.col[i]);
    const std::uint32_t own = ids[std::uint64_t(col) * ts.rows + static_cast<std::uint64_t>(r)];
    bool isInterior = true;
    for (int dc = -reach; dc <= reach && isInterior; ++dc) {
      for (int dr = -reach; dr <= reach && isInterior; ++dr) {
        const int rr = r + dr, cc = col + dc;
        if (rr < 0 || cc < 0 || rr >= static_cast<int>(ts.rows) || cc >= static_cast<int>(ts.cols)) continue;
        isInterior = ids[std::uint64_t(cc) * ts.rows + static_cast<std::uint64_t>(rr)] == own;
      }
    }
    if (!isInterior) continue;
    out.positions.push_back(c.positions[i]);
    out.normals.push_back(c.normals[i]);
    out.scanIndex.push_back(c.scanIndex[i]);
    out.row.push_back(c.row[i]);
    out.col.push_back(c.col[i]);
  }
  return out;
}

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
  Evaluated e{simulation::describeTruth(scene, poses, settings, files), 0, {}, {}};
  simulation::SimulatedScans& s = scans.value();
  auto r = estimateNormals(s.dataset);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.value().neighbourhood, NeighbourhoodKind::ScanGrid);
  const core::PointCloud& cloud = s.dataset.cloud;
  e.pointCount = cloud.pointCount();
  e.all = simulation::evaluateNormalsBySurface(cloud, cloud.normals, e.truth, s.pixelInstances);
  const core::PointCloud inner = interiorPoints(s, e.truth, 3);
  e.interior = simulation::evaluateNormalsBySurface(inner, inner.normals, e.truth, s.pixelInstances);
  return e;
}

class SurfaceNormals : public testing::TestWithParam<SurfaceCase> {};

TEST_P(SurfaceNormals, EveryLargePlaneHasFewWrongNormalsTheCeilingAboveTheScannersIncluded) {
  const Evaluated e = simulateAndEvaluate(GetParam());
  std::size_t checked = 0;
  for (const simulation::SurfaceNormalStats& s : e.all) {
    const simulation::TruthInstance* t = e.truth.find(s.instance);
    if (t->primitive.type != core::PrimitiveType::Plane || s.points * 100 <= e.pointCount) continue;
    ++checked;
    const std::string what = t->objectName + " (instance " + std::to_string(s.instance) + "), " + caseName(GetParam());
    EXPECT_LT(s.beyond60Deg, 0.005) << what << ": " << s.points << " points";
    for (const simulation::SurfaceNormalStats& in : e.interior) {
      if (in.instance != s.instance) continue;
      EXPECT_GE(in.within10Deg, 0.97) << what << ", away from its edges: " << in.points << " points";
    }
    // Floor and ceiling: all their points, edges included (the ceiling holds the poles).
    if (t->className == "ceiling" || t->className == "floor") {
      EXPECT_GE(s.within10Deg, 0.97) << what;
    }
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

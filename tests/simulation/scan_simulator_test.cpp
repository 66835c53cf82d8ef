#include "simulation/scan_simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/primitive_geometry.h"
#include "simulation/plane_recovery.h"
#include "simulation/room_scene.h"

namespace pcan::simulation {
namespace {

ScanSettings smallGrid(std::uint64_t seed) {
  ScanSettings s;
  s.rows = 90;
  s.cols = 180;
  s.seed = seed;
  return s;
}

SimulatedScans simulateRoom(std::uint64_t seed, int scans = 2) {
  auto r = simulateScans(makeFurnishedRoom(seed), furnishedRoomScanners(scans, seed), smallGrid(seed));
  EXPECT_TRUE(r.ok());
  return std::move(r.value());
}

// The refurnished rooms (issue 18's other rooms): the seed chooses the furniture, every piece is
// seen, and no scanner stands inside one (its scan would then be mostly that piece).
TEST(RefurnishedRoom, TheSeedChoosesTheFurnitureAndEveryPieceIsSeen) {
  std::vector<std::set<std::string>> rooms;
  for (std::uint64_t seed : {2u, 3u, 5u}) {
    const Scene scene = makeRefurnishedRoom(seed);
    auto r = simulateScans(scene, furnishedRoomScanners(3, seed), smallGrid(seed));
    ASSERT_TRUE(r.ok());
    std::set<std::string> objects, seen;
    for (const auto& surface : scene.surfaces()) objects.insert(surface.objectName);
    for (std::size_t scan = 0; scan < 3; ++scan) {
      std::map<std::string, std::size_t> count;
      for (std::uint32_t id : r.value().pixelInstances[scan]) {
        if (id == kNoInstance) continue;
        const SceneSurface& surface = scene.surfaces()[id - 1];
        seen.insert(surface.objectName);
        ++count[surface.className];
      }
      const auto most = std::max_element(count.begin(), count.end(),
                                         [](const auto& a, const auto& b) { return a.second < b.second; });
      EXPECT_TRUE(most->first == "wall" || most->first == "ceiling" || most->first == "floor")
          << "seed " << seed << " scan " << scan << " sees mostly " << most->first;
    }
    EXPECT_EQ(seen, objects) << "seed " << seed;
    rooms.push_back(objects);
  }
  EXPECT_TRUE(rooms[1].count("chair 5") && rooms[1].count("cabinet 2") && !rooms[1].count("shelf 1"));  // seed 3
  EXPECT_TRUE(rooms[0].count("shelf 1") && rooms[0].count("chair 4") && !rooms[0].count("chair 5"));    // seed 2
  EXPECT_NE(rooms[0], rooms[2]);
}

// Every valid point lies on the primitive of the instance its pixel names, within the range noise.
TEST(ScanSimulator, EveryPointLiesOnItsTrueInstance) {
  const Scene scene = makeFurnishedRoom(3);
  const auto poses = furnishedRoomScanners(2, 3);
  ScanSettings settings = smallGrid(3);
  auto r = simulateScans(scene, poses, settings);
  ASSERT_TRUE(r.ok());
  const core::Dataset& d = r.value().dataset;
  ASSERT_EQ(d.maps.size(), 2u);
  ASSERT_TRUE(d.validate().ok());
  std::size_t checked = 0, beyond3Sigma = 0;
  std::set<std::uint32_t> seen;
  for (std::size_t i = 0; i < d.cloud.pointCount(); ++i) {
    const std::size_t scan = d.cloud.scanIndex[i];
    const std::uint64_t k = std::uint64_t{d.cloud.col[i]} * settings.rows + d.cloud.row[i];
    const std::uint32_t id = r.value().pixelInstances[scan][k];
    ASSERT_NE(id, kNoInstance);
    ASSERT_GE(id, 1u);
    ASSERT_LE(id, scene.surfaces().size());
    seen.insert(id);
    const core::Primitive p = primitiveOf(scene.surfaces()[id - 1].shape);
    const double distance = std::abs(core::primitiveSignedDistance(p, d.cloud.globalPosition(i)));
    ASSERT_LT(distance, 6 * settings.rangeNoiseM) << "point " << i;
    beyond3Sigma += distance > 3 * settings.rangeNoiseM;
    ++checked;
    // The pixel maps back to the point.
    EXPECT_EQ(d.maps[scan].pointIndex[std::uint64_t{d.cloud.row[i]} * settings.cols + d.cloud.col[i]],
              static_cast<std::int32_t>(i));
  }
  EXPECT_GT(checked, 25000u);
  EXPECT_LT(static_cast<double>(beyond3Sigma) / static_cast<double>(checked), 0.01);
  EXPECT_GT(seen.size(), 40u);  // furniture, not only the room shell
  // Windows and the door: some rays leave the room.
  std::size_t invalid = 0;
  for (const auto& truth : r.value().pixelInstances) {
    for (std::uint32_t id : truth) invalid += id == kNoInstance;
  }
  EXPECT_GT(invalid, 100u);
  EXPECT_EQ(invalid + d.cloud.pointCount(), 2u * settings.rows * settings.cols);
}

// The scale benchmark's floor: each room the furnished room of its seed moved onto its place in
// the grid, its objects named after the room; each room's scanners see mostly their own room.
TEST(ScanSimulator, AFloorOfRoomsIsEachRoomMovedToItsPlace) {
  const Scene floor = makeFloorOfRooms(3, 5);
  std::size_t surfaces = 0;
  for (int r = 0; r < 3; ++r) surfaces += makeFurnishedRoom(5 + static_cast<std::uint64_t>(r)).surfaces().size();
  ASSERT_EQ(floor.surfaces().size(), surfaces);
  EXPECT_EQ(floor.surfaces().front().objectName.rfind("room 1 ", 0), 0u);
  EXPECT_EQ(floor.surfaces().back().objectName.rfind("room 3 ", 0), 0u);
  const auto poses = floorOfRoomsScanners(3, 2, 5);
  ASSERT_EQ(poses.size(), 6u);
  // Rooms 1, 2 on the first row (9 m apart), room 3 on the next (7 m on); the same spots inside.
  const auto single = furnishedRoomScanners(2, 7);
  EXPECT_TRUE(poses[4].position.isApprox(single[0].position + Eigen::Vector3d(0, 7, 0)));
  auto r = simulateScans(floor, poses, smallGrid(5));
  ASSERT_TRUE(r.ok());
  std::vector<std::size_t> own(6, 0), all(6, 0);
  const auto instances = pointInstances(r.value());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const std::size_t scan = r.value().dataset.cloud.scanIndex[i];
    ++all[scan];
    const std::string& name = floor.surfaces()[instances[i] - 1].objectName;
    own[scan] += name.rfind("room " + std::to_string(scan / 2 + 1) + " ", 0) == 0;
  }
  for (std::size_t scan = 0; scan < 6; ++scan) {
    EXPECT_GT(static_cast<double>(own[scan]), 0.95 * static_cast<double>(all[scan])) << "scan " << scan;
  }
}

TEST(ScanSimulator, PointsFollowTheScannerEmissionOrder) {
  const SimulatedScans s = simulateRoom(4, 1);
  const core::PointCloud& c = s.dataset.cloud;
  for (std::size_t i = 1; i < c.pointCount(); ++i) {
    const std::uint64_t before = std::uint64_t{c.col[i - 1]} * 90 + c.row[i - 1];
    const std::uint64_t now = std::uint64_t{c.col[i]} * 90 + c.row[i];
    ASSERT_LT(before, now) << i;
  }
}

TEST(ScanSimulator, TheSameSeedGivesTheSameScansAndAnotherSeedOthers) {
  const SimulatedScans a = simulateRoom(7), b = simulateRoom(7), c = simulateRoom(8);
  ASSERT_EQ(a.dataset.cloud.pointCount(), b.dataset.cloud.pointCount());
  for (std::size_t i = 0; i < a.dataset.cloud.pointCount(); ++i) {
    ASSERT_EQ(a.dataset.cloud.positions[i], b.dataset.cloud.positions[i]);
    ASSERT_EQ(a.dataset.cloud.intensity[i], b.dataset.cloud.intensity[i]);
  }
  EXPECT_EQ(a.pixelInstances[1], b.pixelInstances[1]);
  EXPECT_NE(a.pixelInstances[0], c.pixelInstances[0]);
}

TEST(ScanSimulator, NoiseFreeRangesAreExact) {
  ScanSettings settings = smallGrid(5);
  settings.rangeNoiseM = 0;
  const Scene scene = makeFurnishedRoom(5);
  auto r = simulateScans(scene, furnishedRoomScanners(1, 5), settings);
  ASSERT_TRUE(r.ok());
  const core::Dataset& d = r.value().dataset;
  for (std::size_t i = 0; i < d.cloud.pointCount(); ++i) {
    const std::uint32_t id =
        r.value().pixelInstances[0][std::uint64_t{d.cloud.col[i]} * settings.rows + d.cloud.row[i]];
    const core::Primitive p = primitiveOf(scene.surfaces()[id - 1].shape);
    ASSERT_LT(std::abs(core::primitiveSignedDistance(p, d.cloud.globalPosition(i))), 2e-5) << i;  // float offsets
  }
}

TEST(ScanSimulator, RejectsBadSettings) {
  ScanSettings s = smallGrid(1);
  s.rows = 1;
  EXPECT_FALSE(simulateScans(makeFurnishedRoom(1), furnishedRoomScanners(1, 1), s).ok());
  s = smallGrid(1);
  s.elevationMinRad = 1.0;
  s.elevationMaxRad = 0.5;
  EXPECT_FALSE(simulateScans(makeFurnishedRoom(1), furnishedRoomScanners(1, 1), s).ok());
  EXPECT_FALSE(simulateScans(makeFurnishedRoom(1), {}, smallGrid(1)).ok());
}

}  // namespace
}  // namespace pcan::simulation

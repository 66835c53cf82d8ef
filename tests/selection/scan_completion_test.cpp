#include "selection/scan_completion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>

#include "selection/region_growing.h"
#include "simulated_room.h"

namespace pcan::selection {
namespace {

// A region grown on scan 0 from its most central table pixel, then completed: what is added comes
// from scan 1 and is table; and it is most of scan 1's table points that lie within 2 cm of the
// scan 0 selection (checked by brute force over the two sets).
TEST(ScanCompletion, AddsTheOtherScansPointsOfTheSameTable) {
  const test::SimulatedRoom t(2, 300, 600, true);
  const core::PointCloud& cloud = t.dataset.cloud;
  const core::PanoramicMap& m = t.dataset.maps[0];
  int around = 0;
  const std::uint32_t seed = t.mostCentralPixel(0, "table", around);
  auto grown = RegionGrowth::grow(t.dataset, 0, seed / m.cols, seed % m.cols, Similarity::Colour);
  ASSERT_TRUE(grown.ok());
  const std::vector<std::uint32_t> first = grown.value().at(25.0).points;
  ASSERT_GT(first.size(), 200u);

  const spatial::KdTree tree(cloud);
  auto completed = completeAcrossScans(cloud, tree, first);
  ASSERT_TRUE(completed.ok());
  std::vector<std::uint32_t> added;
  std::set_difference(completed.value().begin(), completed.value().end(), first.begin(), first.end(),
                      std::back_inserter(added));
  ASSERT_GT(added.size(), 100u);
  std::size_t table = 0;
  for (std::uint32_t v : added) {
    EXPECT_EQ(cloud.scanIndex[v], 1u);
    table += t.classOfPoint[v] == "table";
  }
  EXPECT_GE(static_cast<double>(table) / static_cast<double>(added.size()), 0.99);

  // Brute force: scan 1's table points within 2 cm of a selected scan 0 point.
  std::size_t reachable = 0, reached = 0;
  for (std::uint32_t v = 0; v < cloud.pointCount(); ++v) {
    if (cloud.scanIndex[v] != 1 || t.classOfPoint[v] != "table") continue;
    const Eigen::Vector3f pv(cloud.positions[v].x, cloud.positions[v].y, cloud.positions[v].z);
    bool near = false;
    for (std::uint32_t u : first) {
      const Eigen::Vector3f pu(cloud.positions[u].x, cloud.positions[u].y, cloud.positions[u].z);
      if ((pu - pv).squaredNorm() <= 0.02f * 0.02f) {
        near = true;
        break;
      }
    }
    if (!near) continue;
    ++reachable;
    reached += std::binary_search(added.begin(), added.end(), v);
  }
  ASSERT_GT(reachable, 100u);
  // The misses are rim points whose estimated normals tilt toward the table's sides (the 15 degree
  // test rejects them); 92.7 % when this test was written.
  EXPECT_GE(static_cast<double>(reached) / static_cast<double>(reachable), 0.9);
}

TEST(ScanCompletion, NeedsScansAndNormals) {
  core::PointCloud plain;
  plain.positions = {{0, 0, 0}, {1, 0, 0}};
  const spatial::KdTree tree(plain);
  const auto r = completeAcrossScans(plain, tree, {0});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("scan"), std::string::npos);
}

}  // namespace
}  // namespace pcan::selection

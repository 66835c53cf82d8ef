#include "selection/object_selection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "simulated_room.h"

namespace pcan::selection {
namespace {

const test::SimulatedRoom& room() {
  static const test::SimulatedRoom r(1, 400, 800, true);
  return r;
}

// For each instance of `className` with at least minPoints points: a click on its point nearest
// its centroid must select at least 95 % of it and nothing else beyond 1 % of the selection.
void expectOneClickSelects(const std::string& className, std::size_t minPoints) {
  const test::SimulatedRoom& r = room();
  const core::PointCloud& cloud = r.dataset.cloud;
  const spatial::KdTree tree(cloud);
  std::map<std::uint32_t, std::vector<std::uint32_t>> pointsOf;
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    if (r.classOfPoint[i] == className) pointsOf[r.instanceOfPoint[i]].push_back(i);
  }
  int tested = 0;
  for (const auto& [instance, points] : pointsOf) {
    if (points.size() < minPoints) continue;
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (std::uint32_t i : points)
      centroid += Eigen::Vector3f(cloud.positions[i].x, cloud.positions[i].y, cloud.positions[i].z);
    centroid /= static_cast<float>(points.size());
    const std::uint32_t seed = *std::min_element(points.begin(), points.end(), [&](std::uint32_t a, std::uint32_t b) {
      const auto& pa = cloud.positions[a];
      const auto& pb = cloud.positions[b];
      return (Eigen::Vector3f(pa.x, pa.y, pa.z) - centroid).squaredNorm() <
             (Eigen::Vector3f(pb.x, pb.y, pb.z) - centroid).squaredNorm();
    });
    auto selected = selectSmoothRegion(cloud, tree, seed);
    ASSERT_TRUE(selected.ok());
    std::size_t hits = 0;
    for (std::uint32_t i : selected.value()) hits += r.instanceOfPoint[i] == instance;
    const double recall = static_cast<double>(hits) / static_cast<double>(points.size());
    const double others = 1.0 - static_cast<double>(hits) / static_cast<double>(selected.value().size());
    EXPECT_GE(recall, 0.95) << className << " " << instance << ": " << points.size() << " points";
    EXPECT_LT(others, 0.01) << className << " " << instance;
    ++tested;
  }
  EXPECT_GT(tested, 0);
}

TEST(ObjectSelection, OneClickTakesAWholeWallAndNothingElse) {
  expectOneClickSelects("wall", 20000);
}

TEST(ObjectSelection, OneClickTakesTheFloor) {
  expectOneClickSelects("floor", 20000);
}

// The kept neighbour graph gives the same regions as tree queries (ties at the 16th place aside).
TEST(ObjectSelection, TheNeighbourGraphGrowsTheSameRegions) {
  const test::SimulatedRoom& r = room();
  const core::PointCloud& cloud = r.dataset.cloud;
  const spatial::KdTree tree(cloud);
  const spatial::NeighbourGraph graph(tree, 16);
  ASSERT_EQ(graph.pointCount(), cloud.pointCount());
  for (std::uint32_t i = 0; i < cloud.pointCount(); i += 997) {  // each point's set equals knn()'s
    const auto& p = cloud.positions[i];
    auto expected = tree.knn({p.x, p.y, p.z}, 16);
    std::vector<std::uint32_t> want, got(graph.neighbours(i).begin(), graph.neighbours(i).end());
    for (const auto& n : expected) want.push_back(n.id);
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want) << i;
  }
  for (std::uint32_t seed : {100u, static_cast<std::uint32_t>(cloud.pointCount() / 2)}) {
    const auto a = selectSmoothRegion(cloud, tree, seed);
    const auto b = selectSmoothRegion(cloud, graph, seed);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a.value(), b.value());
  }
}

TEST(ObjectSelection, RefusesBadInput) {
  const test::SimulatedRoom& r = room();
  const spatial::KdTree tree(r.dataset.cloud);
  EXPECT_FALSE(
      selectSmoothRegion(r.dataset.cloud, tree, static_cast<std::uint32_t>(r.dataset.cloud.pointCount())).ok());
  core::PointCloud bare;
  bare.positions = r.dataset.cloud.positions;
  const spatial::KdTree bareTree(bare);
  const auto noNormals = selectSmoothRegion(bare, bareTree, 0);
  ASSERT_FALSE(noNormals.ok());
  EXPECT_NE(noNormals.error().message.find("normals"), std::string::npos);
}

}  // namespace
}  // namespace pcan::selection

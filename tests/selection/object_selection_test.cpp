#include "selection/object_selection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <string>

#include "selection/plane_continuation.h"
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

// Three rooms scanned from three places (`pcannotate simulate --seed S`), on a small grid: walls
// seen edge-on, patches where scans overlap and the ceiling above each scanner sample the surfaces
// unevenly, and noise lifts near points' curvature. Issue 12: a click on a wall took 8 points, walls
// reached 0.035 and 0.169, the ceiling 0.003.
const test::SimulatedRoom& scannedRoom(std::uint64_t seed) {
  static std::map<std::uint64_t, test::SimulatedRoom> rooms;
  auto it = rooms.find(seed);
  if (it == rooms.end()) it = rooms.try_emplace(seed, 3, 300u, 600u, true, seed).first;
  return it->second;
}

Eigen::Vector3f positionOf(const core::PointCloud& cloud, std::uint32_t i) {
  return {cloud.positions[i].x, cloud.positions[i].y, cloud.positions[i].z};
}

// The surface's largest piece in the scans, its points linked within 5 cm (the truth's own
// connectivity, by a brute radius search): the wall inside a ring hung 2 cm in front of it is cut
// off by the ring's shadow in every scan, and no growth along the surface can reach it.
std::vector<std::uint32_t> largestPiece(const core::PointCloud& cloud, const spatial::KdTree& tree,
                                        const std::vector<std::uint32_t>& surface, const std::vector<std::uint32_t>& instanceOf) {
  std::vector<int> piece(cloud.pointCount(), -1);
  std::vector<std::uint32_t> best, current, stack;
  std::vector<spatial::Neighbour> near;
  int next = 0;
  for (std::uint32_t start : surface) {
    if (piece[start] >= 0) continue;
    current.clear();
    stack = {start};
    piece[start] = next;
    while (!stack.empty()) {
      const std::uint32_t u = stack.back();
      stack.pop_back();
      current.push_back(u);
      tree.radius(positionOf(cloud, u), 0.05f, near, false);
      for (const spatial::Neighbour& n : near) {
        if (piece[n.id] < 0 && instanceOf[n.id] == instanceOf[start]) {
          piece[n.id] = next;
          stack.push_back(n.id);
        }
      }
    }
    ++next;
    if (current.size() > best.size()) best = current;
  }
  return best;
}

// A click on a wall, the floor, the ceiling or the table top, at its middle and at five seeded
// random points of its largest piece, selects at least 95 % of that piece, and others make under
// 1 % of the selection. Issue 12: the floor took the shelf's bottom board 6 cm above it (2.3 %
// others), and in room 7 clicks on wall 5 beside the shelf took 27 % of it (the rest lies beyond
// the shadows of the shelf and the pipe, which the plane's continuation now crosses).
void expectEverySurfaceTakenWhole(std::uint64_t roomSeed) {
  const test::SimulatedRoom& r = scannedRoom(roomSeed);
  const core::PointCloud& cloud = r.dataset.cloud;
  const spatial::KdTree tree(cloud);
  std::map<std::uint32_t, std::vector<std::uint32_t>> pointsOf;
  std::map<std::uint32_t, std::size_t> tableFaces;
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    const std::string& c = r.classOfPoint[i];
    if (c == "wall" || c == "floor" || c == "ceiling" || c == "table") pointsOf[r.instanceOfPoint[i]].push_back(i);
    if (c == "table") ++tableFaces[r.instanceOfPoint[i]];
  }
  // The table's top is its largest face; its legs and edges are not the surface clicked.
  const auto top = std::max_element(tableFaces.begin(), tableFaces.end(),
                                    [](const auto& a, const auto& b) { return a.second < b.second; });
  for (const auto& [instance, count] : tableFaces) {
    if (instance != top->first) pointsOf.erase(instance);
  }
  for (const auto& [instance, points] : pointsOf) {
    const std::vector<std::uint32_t> piece = largestPiece(cloud, tree, points, r.instanceOfPoint);
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (std::uint32_t i : piece) centroid += positionOf(cloud, i);
    centroid /= static_cast<float>(piece.size());
    std::vector<std::uint32_t> clicks{*std::min_element(piece.begin(), piece.end(), [&](std::uint32_t a, std::uint32_t b) {
      return (positionOf(cloud, a) - centroid).squaredNorm() < (positionOf(cloud, b) - centroid).squaredNorm();
    })};
    std::mt19937 rng(static_cast<std::uint32_t>(roomSeed * 1000 + instance));
    std::uniform_int_distribution<std::size_t> pick(0, piece.size() - 1);
    // A click at least 5 cm from any other surface: on a crease (a room's corner) the point's
    // normal is the crease's, and which side it belongs to is the user's guess, not the tool's.
    std::vector<spatial::Neighbour> near;
    while (clicks.size() < 6) {
      const std::uint32_t click = piece[pick(rng)];
      tree.radius(positionOf(cloud, click), 0.05f, near, false);
      if (std::all_of(near.begin(), near.end(), [&](const spatial::Neighbour& n) {
            return r.instanceOfPoint[n.id] == instance;
          })) {
        clicks.push_back(click);
      }
    }
    for (std::uint32_t click : clicks) {
      auto selected = selectSmoothRegion(cloud, r.dataset.maps, tree, click);
      ASSERT_TRUE(selected.ok());
      std::size_t hits = 0;
      for (std::uint32_t i : selected.value()) hits += r.instanceOfPoint[i] == instance;
      std::size_t pieceHits = 0;
      for (std::uint32_t i : piece) pieceHits += std::binary_search(selected.value().begin(), selected.value().end(), i);
      const double recall = static_cast<double>(pieceHits) / static_cast<double>(piece.size());
      const double others = 1.0 - static_cast<double>(hits) / static_cast<double>(selected.value().size());
      const std::string what = r.objectOfPoint[points.front()] + " (" + r.classOfPoint[points.front()] +
                               ") in room " + std::to_string(roomSeed) + ", click " + std::to_string(click);
      EXPECT_GE(recall, 0.95) << what << ": " << pieceHits << " of " << piece.size();
      EXPECT_LT(others, 0.01) << what << ": " << selected.value().size() - hits << " others";
    }
  }
}

TEST(ObjectSelection, EverySurfaceOfRoom1IsTakenWholeFromAnyClick) { expectEverySurfaceTakenWhole(1); }
TEST(ObjectSelection, EverySurfaceOfRoom3IsTakenWholeFromAnyClick) { expectEverySurfaceTakenWhole(3); }
TEST(ObjectSelection, EverySurfaceOfRoom7IsTakenWholeFromAnyClick) { expectEverySurfaceTakenWhole(7); }

// Two equal tables 1.4 m apart, their tops at one height, on the floor of a 7 x 5 m room scanned
// from between them: a click on one top takes that top, and the plane's continuation across gaps
// (object_selection.h) does not carry it over to the other's.
TEST(ObjectSelection, OneClickKeepsTwoCoplanarTablesApart) {
  simulation::Scene scene;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  scene.add({"floor", "floor", {150, 110, 80}, 0.45f}, simulation::PlanarPatch{{0, 0, 0}, x, y, {{0, 0, 7, 5}}, {}});
  std::uint32_t tableTop[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const simulation::SurfaceLook table{"table " + std::to_string(k + 1), "table", {120, 72, 40}, 0.5f};
    scene.addBox(table, {2.0 + 3.0 * k, 2.5, 0.74}, {0.8, 0.45, 0.02});
    tableTop[k] = static_cast<std::uint32_t>(scene.surfaces().size()) - 1;  // the +z face: the fifth of six
  }
  simulation::ScanSettings s;
  s.rows = 300;
  s.cols = 1000;
  auto sim = simulation::simulateScans(scene, {{{3.5, 1.3, 1.5}, 0.3}, {{3.5, 3.7, 1.5}, 2.0}}, s);
  ASSERT_TRUE(sim.ok());
  const std::vector<std::uint32_t> instanceOf = simulation::pointInstances(sim.value());
  core::Dataset dataset = std::move(sim.value().dataset);
  ASSERT_TRUE(spatial::estimateNormals(dataset, spatial::NormalOptions{}).ok());
  const spatial::KdTree tree(dataset.cloud);
  for (int k = 0; k < 2; ++k) {
    std::vector<std::uint32_t> top;
    for (std::uint32_t i = 0; i < dataset.cloud.pointCount(); ++i) {
      if (instanceOf[i] == tableTop[k]) top.push_back(i);
    }
    ASSERT_GT(top.size(), 1000u);
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (std::uint32_t i : top) centroid += positionOf(dataset.cloud, i);
    centroid /= static_cast<float>(top.size());
    const std::uint32_t click = *std::min_element(top.begin(), top.end(), [&](std::uint32_t a, std::uint32_t b) {
      return (positionOf(dataset.cloud, a) - centroid).squaredNorm() < (positionOf(dataset.cloud, b) - centroid).squaredNorm();
    });
    auto selected = selectSmoothRegion(dataset.cloud, dataset.maps, tree, click);
    ASSERT_TRUE(selected.ok());
    std::size_t own = 0, other = 0;
    for (std::uint32_t i : selected.value()) {
      own += instanceOf[i] == tableTop[k];
      other += instanceOf[i] == tableTop[1 - k];
    }
    EXPECT_GE(static_cast<double>(own) / static_cast<double>(top.size()), 0.95) << "table " << k + 1;
    EXPECT_EQ(other, 0u) << "table " << k + 1;
  }
}

// The plane's continuation finds its candidates in the octree or by a pass over the cloud (issue
// 16: at 100 M points the pass was most of a click): the same selection either way, from a click at
// the middle of every wall, the floor and the ceiling, some of which continue across shadows.
TEST(ObjectSelection, TheOctreeGivesTheContinuationTheSamePointsAsAPassOverTheCloud) {
  const test::SimulatedRoom& r = room();
  const core::PointCloud& cloud = r.dataset.cloud;
  const spatial::KdTree tree(cloud);
  const spatial::Octree octree(cloud);
  std::map<std::uint32_t, std::vector<std::uint32_t>> pointsOf;
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    const std::string& c = r.classOfPoint[i];
    if (c == "wall" || c == "floor" || c == "ceiling") pointsOf[r.instanceOfPoint[i]].push_back(i);
  }
  int continued = 0;
  for (const auto& [instance, points] : pointsOf) {
    const std::uint32_t click = points[points.size() / 2];
    SmoothGrowth withOctree, grownOnly;
    withOctree.octree = &octree;
    grownOnly.acrossGaps.maxGapM = 0;
    const auto byPass = selectSmoothRegion(cloud, r.dataset.maps, tree, click);
    const auto byOctree = selectSmoothRegion(cloud, r.dataset.maps, tree, click, withOctree);
    const auto grown = selectSmoothRegion(cloud, r.dataset.maps, tree, click, grownOnly);
    ASSERT_TRUE(byPass.ok() && byOctree.ok() && grown.ok());
    EXPECT_EQ(byOctree.value(), byPass.value()) << r.classOfPoint[click] << " " << instance;
    continued += byPass.value().size() > grown.value().size();
  }
  EXPECT_GT(continued, 0) << "no click continued across a gap: the comparison tested nothing";
}

// A plane cut into patches 50 cm wide by gaps of 20 cm (the default joins gaps up to 35 cm) for
// 8 m from the grown region, then a 1 m gap and one more patch: the continuation follows the
// whole chain, though it reaches far beyond the window it first looks in around the region, and
// stops at the wide gap; the octree's candidates and the pass over the cloud agree.
TEST(ObjectSelection, TheContinuationFollowsAChainOfGapsFarBeyondTheRegion) {
  core::PointCloud cloud;
  std::vector<std::uint32_t> region, chain, beyond;
  const auto addPatch = [&](double x0, std::vector<std::uint32_t>& into) {
    for (int i = 0; i < 50; ++i) {
      for (int j = 0; j < 50; ++j) {
        into.push_back(static_cast<std::uint32_t>(cloud.positions.size()));
        cloud.positions.push_back({static_cast<float>(x0 + 0.01 * i), static_cast<float>(0.01 * j), 0.0f});
      }
    }
  };
  addPatch(0.0, region);
  double x = 0.0;
  for (int k = 0; k < 11; ++k) addPatch(x += 0.7, chain);
  addPatch(x + 1.5, beyond);
  cloud.normals.assign(cloud.positions.size(), core::Vec3f{0, 0, 1});
  const spatial::Octree octree(cloud);
  const std::vector<std::uint32_t> byPass = continueAcrossGaps(cloud, region);
  const std::vector<std::uint32_t> byOctree = continueAcrossGaps(cloud, region, {}, &octree);
  EXPECT_EQ(byOctree, byPass);
  std::vector<std::uint32_t> expected = region;
  expected.insert(expected.end(), chain.begin(), chain.end());
  EXPECT_EQ(byPass, expected);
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

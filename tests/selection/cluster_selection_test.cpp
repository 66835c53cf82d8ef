#include "selection/cluster_selection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "simulated_room.h"
#include "support/test_support.h"

namespace pcan::selection {
namespace {

const test::SimulatedRoom& room() {
  static const test::SimulatedRoom r(1, 800, 1600, true);
  return r;
}

std::vector<std::uint32_t> pointsOf(const std::string& object) {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t i = 0; i < room().objectOfPoint.size(); ++i) {
    if (room().objectOfPoint[i] == object) ids.push_back(i);
  }
  return ids;
}

// The object's point nearest its centroid: where a user would click it.
std::uint32_t middleOf(const std::vector<std::uint32_t>& ids) {
  const core::PointCloud& cloud = room().dataset.cloud;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  const auto at = [&](std::uint32_t i) {
    return Eigen::Vector3d(cloud.positions[i].x, cloud.positions[i].y, cloud.positions[i].z);
  };
  for (std::uint32_t i : ids) centroid += at(i);
  centroid /= static_cast<double>(ids.size());
  return *std::min_element(ids.begin(), ids.end(), [&](std::uint32_t a, std::uint32_t b) {
    return (at(a) - centroid).squaredNorm() < (at(b) - centroid).squaredNorm();
  });
}

struct Score {
  double recall, others;
};

Score score(const std::vector<std::uint32_t>& selected, const std::string& object, std::size_t truth) {
  std::size_t hits = 0;
  for (std::uint32_t i : selected) hits += room().objectOfPoint[i] == object;
  return {static_cast<double>(hits) / static_cast<double>(truth),
          1.0 - static_cast<double>(hits) / static_cast<double>(selected.size())};
}

// Every piece of furniture standing on the floor or against a wall, clicked in its middle, comes
// whole (a chair's legs, seat and back are separate surfaces of the truth) and alone.
TEST(ClusterSelection, OneClickTakesAWholePieceOfFurniture) {
  const core::PointCloud& cloud = room().dataset.cloud;
  const spatial::KdTree tree(cloud);
  int tested = 0;
  for (const std::string object : {"chair 1", "chair 2", "chair 3", "ball 1", "cabinet 1", "shelf 1"}) {
    const std::vector<std::uint32_t> truth = pointsOf(object);
    if (truth.size() < 300) continue;  // hidden from this scanner
    auto selected = selectCluster(cloud, tree, middleOf(truth));
    ASSERT_TRUE(selected.ok());
    const Score s = score(selected.value().ids, object, truth.size());
    EXPECT_GE(s.recall, 0.9) << object << ": " << truth.size() << " points";
    EXPECT_LT(s.others, 0.05) << object;
    EXPECT_GE(selected.value().removedPlanes.size(), 1u) << object;  // the floor at least
    ++tested;
  }
  EXPECT_GE(tested, 4);
}

// The table's legs meet its top on the underside, which no scanner saw: the visible top ends 8 cm
// from them, beyond the tolerance, so a click on the top takes the top (and the ring lying on it)
// but not the legs, and none of the chairs around it.
TEST(ClusterSelection, TheTableTopComesWithoutTheChairsAround) {
  const core::PointCloud& cloud = room().dataset.cloud;
  const spatial::KdTree tree(cloud);
  const std::vector<std::uint32_t> truth = pointsOf("table 1");
  auto selected = selectCluster(cloud, tree, middleOf(truth));
  ASSERT_TRUE(selected.ok());
  std::map<std::string, std::size_t> byObject;
  for (std::uint32_t i : selected.value().ids) ++byObject[room().objectOfPoint[i]];
  std::size_t top = 0;
  for (std::uint32_t i : truth) top += room().classOfPoint[i] == "table" && cloud.positions[i].z + cloud.origin.z() > 0.7;
  EXPECT_GE(static_cast<double>(byObject["table 1"]), 0.95 * static_cast<double>(top));
  for (const char* chair : {"chair 1", "chair 2", "chair 3"}) EXPECT_EQ(byObject[chair], 0u) << chair;
}

// Two boxes 0.5 m apart on a floor, far from the global origin, with exact normals: a click on one
// takes that box, the floor found at its height; without the planes set aside the growth runs
// over the floor into everything.
TEST(ClusterSelection, TheFloorIsWhatKeepsObjectsApart) {
  core::PointCloud c;
  c.origin = {1000, 2000, 50};
  std::vector<int> boxOf;
  const auto add = [&](float x, float y, float z, core::Vec3f n, int box) {
    c.positions.push_back({x, y, z});
    c.normals.push_back(n);
    boxOf.push_back(box);
  };
  for (int i = 0; i <= 200; ++i) {
    for (int j = 0; j <= 200; ++j) add(-2.0f + 0.02f * static_cast<float>(i), -2.0f + 0.02f * static_cast<float>(j), 0.0f, {0, 0, 1}, 0);
  }
  for (int box = 1; box <= 2; ++box) {
    const float x0 = box == 1 ? -0.7f : 0.2f;  // 0.4 m cubes, 0.5 m apart
    for (int i = 0; i <= 40; ++i) {
      for (int j = 0; j <= 40; ++j) {
        const float a = 0.01f * static_cast<float>(i), b = 0.01f * static_cast<float>(j);
        add(x0 + a, 0, b, {0, -1, 0}, box);
        add(x0 + a, 0.4f, b, {0, 1, 0}, box);
        add(x0, a, b, {-1, 0, 0}, box);
        add(x0 + 0.4f, a, b, {1, 0, 0}, box);
        add(x0 + a, b, 0.4f, {0, 0, 1}, box);
      }
    }
  }
  c.curvature.assign(c.pointCount(), 0.0f);
  const spatial::KdTree tree(c);
  // The middle of box 1's top: face 4 of step (20, 20).
  const auto seed = static_cast<std::uint32_t>(std::find(boxOf.begin(), boxOf.end(), 1) - boxOf.begin() +
                                               (20 * 41 + 20) * 5 + 4);
  ASSERT_EQ(boxOf[seed], 1);
  ASSERT_FLOAT_EQ(c.positions[seed].z, 0.4f);
  auto found = selectCluster(c, tree, seed);
  ASSERT_TRUE(found.ok());
  std::size_t inBox = 0, others = 0, boxSize = 0;
  for (int b : boxOf) boxSize += b == 1;
  for (std::uint32_t i : found.value().ids) (boxOf[i] == 1 ? inBox : others) += 1;
  EXPECT_EQ(others, 0u);
  EXPECT_GE(static_cast<double>(inBox), 0.93 * static_cast<double>(boxSize));  // less the bottom 2 cm
  bool floor = false;  // z = 50 in the global frame
  for (const Eigen::Vector4d& p : found.value().removedPlanes) {
    floor = floor || (std::abs(p.z()) > 1 - 1e-6 && std::abs(p.w() / p.z() + 50.0) < 1e-3);
  }
  EXPECT_TRUE(floor);
  ClusterGrowth noPlanes;
  noPlanes.planeSearch.maxPlanes = 0;
  auto leaked = selectCluster(c, tree, seed, noPlanes);
  ASSERT_TRUE(leaked.ok());
  EXPECT_EQ(leaked.value().ids.size(), c.pointCount());
}

// The points of the object linked to the click, from point to point within the sparse gap (a
// ClusterGrowth's maxGapM), leaving out those within the plane distance of the floor or the
// ceiling (2.8 m): the pieces a cluster selection could reach off those planes; sorted. Brute force.
std::vector<std::uint32_t> pieceOf(const core::PointCloud& cloud, const std::vector<std::uint32_t>& object,
                                   std::uint32_t click) {
  const ClusterGrowth growth;
  const auto at = [&](std::uint32_t i) -> Eigen::Vector3d {
    return cloud.origin + Eigen::Vector3d(cloud.positions[i].x, cloud.positions[i].y, cloud.positions[i].z);
  };
  const double apart = growth.planeSearch.distanceM;
  std::vector<std::uint32_t> left;
  for (std::uint32_t i : object) {
    if (i != click && at(i).z() > apart && at(i).z() < 2.8 - apart) left.push_back(i);
  }
  std::vector<std::uint32_t> piece{click}, frontier{click};
  while (!frontier.empty()) {
    const Eigen::Vector3d p = at(frontier.back());
    frontier.pop_back();
    const auto near = std::partition(left.begin(), left.end(),
                                     [&](std::uint32_t i) { return (at(i) - p).norm() > growth.maxGapM; });
    piece.insert(piece.end(), near, left.end());
    frontier.insert(frontier.end(), near, left.end());
    left.erase(near, left.end());
  }
  std::sort(piece.begin(), piece.end());
  return piece;
}

// Three rooms scanned from three places (`pcannotate simulate --seed S`, a small grid), every
// object clicked at its middle and at five seeded random points: each click takes at least 90 %
// of the object (of its piece, where the scans cut the click's piece off the rest) with under 2 %
// others. Issue 12: a ring hung 2 cm from a wall, clicked, took the
// room (the wall was kept as the clicked surface, the click being within 2 cm of it), the ring on
// the table took the table, and later still did where the click lay on its lower flank, under
// 2 cm above the top; a click at the column's foot or head kept the floor or the ceiling and
// flooded the room the same way, and so did a click on a chair's leg at the floor.
const std::map<std::pair<std::uint64_t, std::string>, std::vector<std::uint32_t>> kPartialClicks = {
    {{1, "chair 3"}, {563442, 565936}},
    {{1, "column 1"}, {533601}},
    {{7, "column 1"}, {165944, 605060}},
    {{3, "column 1"}, {1318141, 1323308}},
    {{7, "chair 3"}, {638346, 638844, 640843, 641340, 642844, 648337, 653344}},
    {{3, "chair 3"}, {656882, 657888, 660388, 661372, 661878, 664384, 664387, 664887, 665385, 665880, 668387}},
    {{3, "chair 2"}, {971766, 972230}},
};

void expectEveryObjectTakenAlone(std::uint64_t roomSeed) {
  const test::SimulatedRoom r(3, 500, 1000, true, roomSeed);
  const core::PointCloud& cloud = r.dataset.cloud;
  const spatial::KdTree tree(cloud);
  std::uint32_t clicked = 0;
  for (const std::string object :
       {"chair 1", "chair 2", "chair 3", "cabinet 1", "column 1", "ball 1", "ring 1", "ring 2"}) {
    std::vector<std::uint32_t> truth;
    for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
      if (r.objectOfPoint[i] == object) truth.push_back(i);
    }
    ASSERT_GE(truth.size(), 100u) << object;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    const auto at = [&](std::uint32_t i) {
      return Eigen::Vector3d(cloud.positions[i].x, cloud.positions[i].y, cloud.positions[i].z);
    };
    for (std::uint32_t i : truth) centroid += at(i);
    centroid /= static_cast<double>(truth.size());
    const auto nearestTo = [&](double z) {  // global height, metres
      return *std::min_element(truth.begin(), truth.end(), [&](std::uint32_t a, std::uint32_t b) {
        return std::abs(at(a).z() + cloud.origin.z() - z) < std::abs(at(b).z() + cloud.origin.z() - z);
      });
    };
    std::vector<std::uint32_t> clicks{*std::min_element(truth.begin(), truth.end(), [&](std::uint32_t a, std::uint32_t b) {
      return (at(a) - centroid).squaredNorm() < (at(b) - centroid).squaredNorm();
    })};
    // And five seeded random points of it: where a click lies on the object decides what the
    // rules see (ring 2's lower flank lies within 2 cm of the table top it rests on).
    std::mt19937 rng(static_cast<std::uint32_t>(roomSeed * 1000 + clicked++));
    std::uniform_int_distribution<std::size_t> pick(0, truth.size() - 1);
    for (int k = 0; k < 5; ++k) clicks.push_back(truth[pick(rng)]);
    if (object == "column 1") {  // near its foot and its head, 5 cm from the floor and the ceiling
      clicks.push_back(nearestTo(0.05));
      clicks.push_back(nearestTo(2.75));
    }
    // And every point of a chair within 1 cm of the floor, at the foot of a leg: its nearest
    // points are the floor's, the leg's next row 2.1 cm up (room 7's chair 1 click 1319415 and
    // room 3's chair 1 click 681372 took the room, the floor kept as the clicked surface). And
    // every point of the cabinet within 1 cm of the floor: on the cabinet's front face too, which
    // the plane search finds with points on both sides, and the floor in front "stood on" it (36 /
    // 42 / 46 of them, rooms 1 / 7 / 3, took the click alone, the face set aside as a support).
    if (object.starts_with("chair") || object == "cabinet 1") {
      for (std::uint32_t i : truth) {
        if (at(i).z() + cloud.origin.z() < 0.01) clicks.push_back(i);
      }
    }
    // And the clicks that took part of an object when many points of the chairs and the column
    // were clicked (every third, every 20th): 10-40 % of a chair, the back fitted as one plane between its two faces,
    // tilted, the click on the rear face 2-3 cm off it and the back set aside as the chair's
    // support; the click alone on the column, a vertical strip of it set aside the same way.
    if (const auto found = kPartialClicks.find({roomSeed, object}); found != kPartialClicks.end()) {
      for (std::uint32_t i : found->second) {
        ASSERT_EQ(r.objectOfPoint.at(i), object) << "click " << i << " in room " << roomSeed;  // the simulator changed
        clicks.push_back(i);
      }
    }
    for (std::uint32_t click : clicks) {
      auto selected = selectCluster(cloud, tree, click);
      ASSERT_TRUE(selected.ok());
      std::size_t hits = 0;
      for (std::uint32_t i : selected.value().ids) hits += r.objectOfPoint[i] == object;
      // A piece the scans cut off from the rest (room 7: a leg of chair 3 whose seat no scan sees
      // within 30 cm of it) is what a click on it can take.
      const std::vector<std::uint32_t> piece = pieceOf(cloud, truth, click);
      const bool cutOff = 2 * piece.size() < truth.size();
      if (cutOff) {
        hits = 0;
        for (std::uint32_t i : selected.value().ids) hits += std::binary_search(piece.begin(), piece.end(), i);
      }
      const double recall = static_cast<double>(hits) / static_cast<double>(cutOff ? piece.size() : truth.size());
      const double others = 1.0 - static_cast<double>(hits) / static_cast<double>(selected.value().ids.size());
      EXPECT_GE(recall, 0.9) << object << " in room " << roomSeed << ", click " << click << " (piece " << piece.size() << " of " << truth.size() << ")";
      EXPECT_LT(others, 0.02) << object << " in room " << roomSeed << ", click " << click << ": "
                              << selected.value().ids.size() - hits << " others";
    }
  }
}

TEST(ClusterSelection, EveryObjectOfRoom1IsTakenAlone) { expectEveryObjectTakenAlone(1); }
TEST(ClusterSelection, EveryObjectOfRoom7IsTakenAlone) { expectEveryObjectTakenAlone(7); }
TEST(ClusterSelection, EveryObjectOfRoom3IsTakenAlone) { expectEveryObjectTakenAlone(3); }

// Every grown point asks for the points within the gap: a 2 m gap took minutes (issue 12).
TEST(ClusterSelection, RefusesGapsThatWouldTakeMinutes) {
  const core::PointCloud& cloud = room().dataset.cloud;
  const spatial::KdTree tree(cloud);
  ClusterGrowth wide;
  wide.toleranceM = 2;
  const auto r = selectCluster(cloud, tree, 0, wide);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("at most"), std::string::npos) << r.error().message;
  ClusterGrowth sparse;
  sparse.maxGapM = 1;
  EXPECT_FALSE(selectCluster(cloud, tree, 0, sparse).ok());
}

TEST(ClusterSelection, RefusesBadInput) {
  const core::PointCloud& cloud = room().dataset.cloud;
  const spatial::KdTree tree(cloud);
  EXPECT_FALSE(selectCluster(cloud, tree, static_cast<std::uint32_t>(cloud.pointCount())).ok());
  ClusterGrowth bad;
  bad.toleranceM = 0;
  EXPECT_FALSE(selectCluster(cloud, tree, 0, bad).ok());
  core::PointCloud bare;
  bare.positions = cloud.positions;
  const spatial::KdTree bareTree(bare);
  const auto r = selectCluster(bare, bareTree, 0);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("normals"), std::string::npos);
}

// Issue 12: RANSAC over the 1.5 m around a click finds a chair's back face among its planes; a
// click at the face's edge had neighbours on the next face "standing on" it, the face was set aside
// as the chair's support and the click took 30-40 % of the chair (6 of the clicks below did).
TEST(ClusterSelection, EveryThirdPointOfAChairTakesTheChair) {
  PCAN_RELEASE_ONLY_AT_ROOM_SCALE();
  const test::SimulatedRoom r(3, 500, 1000, true, 1);
  const core::PointCloud& cloud = r.dataset.cloud;
  const spatial::KdTree tree(cloud);
  std::vector<std::uint32_t> truth;
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    if (r.objectOfPoint[i] == "chair 2") truth.push_back(i);
  }
  ASSERT_GE(truth.size(), 900u);
  for (std::size_t k = 0; k < truth.size(); k += 3) {
    auto selected = selectCluster(cloud, tree, truth[k]);
    ASSERT_TRUE(selected.ok());
    std::size_t hits = 0;
    for (std::uint32_t i : selected.value().ids) hits += r.objectOfPoint[i] == "chair 2";
    EXPECT_GE(static_cast<double>(hits) / static_cast<double>(truth.size()), 0.9) << "click " << truth[k];
    EXPECT_LT(1.0 - static_cast<double>(hits) / static_cast<double>(selected.value().ids.size()), 0.02)
        << "click " << truth[k];
  }
}

}  // namespace
}  // namespace pcan::selection

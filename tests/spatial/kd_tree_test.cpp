#include "spatial/kd_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <span>

#include "io/dataset_io.h"
#include "io/ply/ply_reader.h"
#include "spatial/octree.h"
#include "support/test_support.h"

namespace pcan::spatial {
namespace {

float squaredDistance(const core::Vec3f& p, const Eigen::Vector3f& q) {
  const float dx = p.x - q.x(), dy = p.y - q.y(), dz = p.z - q.z();
  return dx * dx + dy * dy + dz * dz;
}

bool isFinite(const core::Vec3f& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Brute force: every finite point's distance, sorted.
std::vector<Neighbour> bruteKnn(const core::PointCloud& c, const Eigen::Vector3f& q, std::size_t k) {
  std::vector<Neighbour> all;
  for (std::uint32_t i = 0; i < c.pointCount(); ++i) {
    if (isFinite(c.positions[i])) all.push_back({i, squaredDistance(c.positions[i], q)});
  }
  const std::size_t keep = std::min(k, all.size());
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(keep), all.end(),
                    [](const auto& a, const auto& b) { return a.squaredDistanceM2 < b.squaredDistanceM2; });
  all.resize(keep);
  return all;
}

std::vector<std::uint32_t> bruteRadius(const core::PointCloud& c, const Eigen::Vector3f& q, float r) {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t i = 0; i < c.pointCount(); ++i) {
    if (squaredDistance(c.positions[i], q) <= r * r) ids.push_back(i);
  }
  return ids;
}

// The tree's answer and brute force agree: same distances (ids may swap only between equal ones).
void expectSameKnn(const std::vector<Neighbour>& tree, const std::vector<Neighbour>& brute) {
  ASSERT_EQ(tree.size(), brute.size());
  for (std::size_t i = 0; i < tree.size(); ++i) {
    EXPECT_FLOAT_EQ(tree[i].squaredDistanceM2, brute[i].squaredDistanceM2) << "rank " << i;
  }
}

// The k-d tree's and the octree's neighbour queries, the same shape.
std::vector<Neighbour> knnOf(const KdTree& tree, const Eigen::Vector3f& q, std::size_t k) {
  return tree.knn(q, k);
}
// Through the buffers, as the growths ask.
std::vector<Neighbour> knnOf(const Octree& octree, const Eigen::Vector3f& q, std::size_t k) {
  std::vector<std::uint32_t> ids(k);
  std::vector<float> d(k);
  std::vector<Neighbour> out(octree.knn(q, k, ids.data(), d.data()));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {ids[i], d[i]};
  return out;
}
std::vector<Neighbour> radiusOf(const NeighbourIndex& tree, const Eigen::Vector3f& q, float r) {
  auto found = tree.radius(q, r);
  EXPECT_TRUE(std::is_sorted(found.begin(), found.end(),
                             [](const auto& a, const auto& b) { return a.squaredDistanceM2 < b.squaredDistanceM2; }));
  return found;
}

template <typename Index>
void checkIndexAgainstBruteForce(const core::PointCloud& cloud, const Index& tree, std::uint32_t seed, float radiusM,
                                 int queries) {
  ASSERT_EQ(tree.pointCount(), cloud.pointCount());
  const auto [lo, hi] = cloud.localBounds();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int n = 0; n < queries; ++n) {
    // Half the queries on data points, half anywhere in the bounds.
    Eigen::Vector3f q;
    if (n % 2 == 0) {
      const auto& p = cloud.positions[rng() % cloud.pointCount()];
      q = {p.x, p.y, p.z};
    } else {
      q = lo + (hi - lo).cwiseProduct(Eigen::Vector3f(u(rng), u(rng), u(rng)));
    }
    const std::vector<Neighbour> brute = bruteKnn(cloud, q, 16);
    expectSameKnn(knnOf(tree, q, 16), brute);
    // Below a bound half the 16th's squared distance: the nearest of brute force's that lie there.
    if (!brute.empty()) {
      const float bound = brute.back().squaredDistanceM2 * 0.5f;
      std::vector<std::uint32_t> within(16);
      std::vector<float> d(16);
      const std::size_t found = tree.knnWithin(q, 16, bound, within.data(), d.data());
      const auto below = static_cast<std::size_t>(std::count_if(
          brute.begin(), brute.end(), [&](const Neighbour& b) { return b.squaredDistanceM2 < bound; }));
      ASSERT_EQ(found, below) << "query " << n;
      for (std::size_t i = 0; i < found; ++i) EXPECT_FLOAT_EQ(d[i], brute[i].squaredDistanceM2) << "rank " << i;
    }
    std::vector<std::uint32_t> ids;
    for (const auto& f : radiusOf(tree, q, radiusM)) {
      ids.push_back(f.id);
      EXPECT_EQ(f.squaredDistanceM2, squaredDistance(cloud.positions[f.id], q));
    }
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(ids, bruteRadius(cloud, q, radiusM)) << "query " << n << ", seed " << seed;
  }
}

// knnNear as a growth asks it: a walk from point to point, each a step to one of the last one's
// 16 nearest (now and then a jump anywhere, as a new batch starts), the hint carried along; the
// bound is the last 16th distance plus the step, or (every third query) half the true 16th, so that
// a search starting deep finds fewer than 16. The answer: brute force's points below the bound.
void checkNearAgainstBruteForce(const core::PointCloud& cloud, const NeighbourIndex& tree, std::uint32_t seed,
                                int queries) {
  std::mt19937 rng(seed);
  const auto anywhere = [&] {
    for (;;) {
      const auto i = static_cast<std::uint32_t>(rng() % cloud.pointCount());
      if (isFinite(cloud.positions[i])) return i;
    }
  };
  SearchHint hint;
  std::uint32_t at = anywhere();
  Eigen::Vector3f last = Eigen::Vector3f::Zero();
  float lastReach = -1;
  std::vector<std::uint32_t> ids(16);
  std::vector<float> d(16);
  for (int n = 0; n < queries; ++n) {
    const core::Vec3f& p = cloud.positions[at];
    const Eigen::Vector3f q(p.x, p.y, p.z);
    const std::vector<Neighbour> brute = bruteKnn(cloud, q, 16);
    float bound = kNoBound;
    if (n % 3 == 2) {
      bound = brute.back().squaredDistanceM2 * 0.5f;
    } else if (lastReach >= 0) {
      const float reach = (lastReach + (q - last).norm()) * (1 + 1e-5f) + 1e-6f;
      bound = reach * reach;
    }
    const std::size_t found = tree.knnNear(q, 16, bound, ids.data(), d.data(), hint);
    const auto below = static_cast<std::size_t>(
        std::count_if(brute.begin(), brute.end(), [&](const Neighbour& b) { return b.squaredDistanceM2 < bound; }));
    ASSERT_EQ(found, below) << "query " << n << ", seed " << seed;
    std::vector<float> sorted(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(found));
    for (std::size_t i = 0; i < found; ++i) {
      EXPECT_EQ(d[i], squaredDistance(cloud.positions[ids[i]], q)) << "query " << n;
    }
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < found; ++i) EXPECT_FLOAT_EQ(sorted[i], brute[i].squaredDistanceM2) << "rank " << i;
    if (n % 3 != 2) {
      last = q;
      lastReach = found == 16 ? std::sqrt(sorted.back()) : -1;
    }
    at = n % 25 == 24 ? anywhere() : brute[rng() % brute.size()].id;
  }
}

// A sequence of queries for knnAlong and brute force's k nearest of each.
struct AlongCase {
  std::size_t k;
  std::vector<Eigen::Vector3f> sequence;
  std::vector<std::vector<Neighbour>> truth;
};

AlongCase alongCase(const core::PointCloud& cloud, std::vector<Eigen::Vector3f> sequence, std::size_t k) {
  AlongCase c{k, std::move(sequence), {}};
  for (const Eigen::Vector3f& q : c.sequence) c.truth.push_back(bruteKnn(cloud, q, k));
  return c;
}

// As a growth asks: each query a step to one of the last one's k nearest, now and then the same
// point again or a jump anywhere.
AlongCase growthLikeCase(const core::PointCloud& cloud, std::uint32_t seed, int queries, std::size_t k) {
  std::mt19937 rng(seed);
  const auto anywhere = [&] {
    for (;;) {
      const auto i = static_cast<std::uint32_t>(rng() % cloud.pointCount());
      if (isFinite(cloud.positions[i])) return i;
    }
  };
  AlongCase c{k, {}, {}};
  for (std::uint32_t at = anywhere(); c.sequence.size() < static_cast<std::size_t>(queries);) {
    const core::Vec3f& p = cloud.positions[at];
    c.sequence.emplace_back(p.x, p.y, p.z);
    c.truth.push_back(bruteKnn(cloud, c.sequence.back(), k));
    const std::vector<Neighbour>& near = c.truth.back();
    const auto r = static_cast<std::uint32_t>(rng() % 40);
    at = r == 0 ? anywhere() : (r == 1 ? at : near[rng() % near.size()].id);
  }
  return c;
}

// knnAlong over the case's sequence given in pieces of 1 to 300, one walk carried across them:
// each answer brute force's k nearest (the same distances).
void checkAlong(const core::PointCloud& cloud, const NeighbourIndex& tree, const AlongCase& c, std::uint32_t seed) {
  std::mt19937 rng(seed);
  NearbyWalk walk;
  const std::size_t k = c.k;
  const std::span<const Eigen::Vector3f> sequence(c.sequence);
  std::vector<std::uint32_t> ids(sequence.size() * k), counts(sequence.size());
  for (std::size_t first = 0; first < sequence.size();) {
    const std::size_t count = std::min<std::size_t>(1 + rng() % 300, sequence.size() - first);
    tree.knnAlong(sequence.subspan(first, count), k, &ids[first * k], &counts[first], walk);
    first += count;
  }
  for (std::size_t j = 0; j < sequence.size(); ++j) {
    const std::vector<Neighbour>& truth = c.truth[j];
    ASSERT_EQ(counts[j], truth.size()) << "query " << j << ", seed " << seed;
    std::vector<float> sorted;
    for (std::size_t i = 0; i < counts[j]; ++i) {
      sorted.push_back(squaredDistance(cloud.positions[ids[j * k + i]], sequence[j]));
    }
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      ASSERT_FLOAT_EQ(sorted[i], truth[i].squaredDistanceM2) << "query " << j << ", rank " << i << ", seed " << seed;
    }
  }
}

// Both indexes: the k-d tree with `leafSize` points a leaf, the octree (octree_neighbours.cpp) with
// its default 64 and with `leafSize`.
void checkAgainstBruteForce(const core::PointCloud& cloud, std::uint32_t seed, float radiusM, int leafSize = 16,
                            int queries = 200) {
  const KdTree kdTree(cloud, leafSize);
  const Octree octree(cloud), smallLeaves(cloud, static_cast<std::uint32_t>(leafSize));
  checkIndexAgainstBruteForce(cloud, kdTree, seed, radiusM, queries);
  checkIndexAgainstBruteForce(cloud, octree, seed, radiusM, queries);
  checkIndexAgainstBruteForce(cloud, smallLeaves, seed, radiusM, queries);
  const std::array<const NeighbourIndex*, 3> indexes{&kdTree, &octree, &smallLeaves};
  for (const NeighbourIndex* index : indexes) checkNearAgainstBruteForce(cloud, *index, seed, queries);
  for (std::size_t k : {16u, 7u}) {
    const AlongCase c = growthLikeCase(cloud, seed, 2 * queries, k);
    for (const NeighbourIndex* index : indexes) checkAlong(cloud, *index, c, seed);
  }
}

TEST(KdTree, MatchesBruteForceOnRandomClouds) {
  for (std::uint32_t seed : {1u, 2u, 3u}) checkAgainstBruteForce(test::makeRandomCloud(5000, seed, false), seed, 8.0f);
}

TEST(KdTree, MatchesBruteForceOnARealScan) {
  PCAN_REQUIRE_SHARED_DATA();
  // Open3D's indoor RGB-D fragment (PROVENANCE.md): 64 365 points, dense surfaces.
  auto d = io::readPly(test::sharedData("ply/open3d-frag115-binary-le-mesh-normals-rgb.ply"));
  ASSERT_TRUE(d.ok());
  checkAgainstBruteForce(d.value().cloud, 7, 0.05f);
}

// The same on the scan that ships with the repository, so a clone without the corpus still checks
// a real scan's structure: two panoramas of a furnished room.
TEST(KdTree, MatchesBruteForceOnTheBundledSampleScan) {
  auto d = io::readDataset({PCAN_SAMPLE_PTX});
  ASSERT_TRUE(d.ok()) << d.error().describe();
  checkAgainstBruteForce(d.value().cloud, 7, 0.1f);
}

TEST(KdTree, MatchesBruteForceWithAnyLeafSize) {
  const auto cloud = test::makeRandomCloud(3000, 11, false);
  for (int leaf : {1, 2, 5, 64, 5000}) checkAgainstBruteForce(cloud, 11, 10.0f, leaf, 60);
}

// Big enough for the parallel part of the build (subtrees of more than 32 768 points), and
// clustered: a dense blob, a thin line and far outliers, where middle splits are unbalanced.
TEST(KdTree, MatchesBruteForceOnALargeClusteredCloud) {
  core::PointCloud c;
  std::mt19937 rng(5);
  std::normal_distribution<float> blob(0.0f, 0.05f);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 150000; ++i) c.positions.push_back({blob(rng), blob(rng), blob(rng)});
  for (int i = 0; i < 50000; ++i) c.positions.push_back({3.0f + u(rng), 0.001f * u(rng), 2.0f});
  for (int i = 0; i < 20; ++i) c.positions.push_back({1000.0f * u(rng), 1000.0f * u(rng), 1000.0f * u(rng)});
  checkAgainstBruteForce(c, 5, 0.02f, 16, 60);
}

TEST(KdTree, CoincidentPointsAreAllFound) {
  core::PointCloud c;
  c.positions.assign(40000, core::Vec3f{1, 2, 3});  // one spot scanned many times
  c.positions.push_back({1, 2, 4});
  KdTree tree(c);
  const auto near = tree.knn({1, 2, 3}, 16);
  ASSERT_EQ(near.size(), 16u);
  for (const auto& n : near) EXPECT_EQ(n.squaredDistanceM2, 0.0f);
  EXPECT_EQ(tree.radius({1, 2, 3}, 0.0f).size(), 40000u);
  EXPECT_EQ(tree.radius({1, 2, 3.5f}, 0.5f).size(), 40001u);
  EXPECT_EQ(tree.knn({1, 2, 5}, 1)[0].id, 40000u);
  const Octree octree(c);  // a leaf at the deepest level holds them all
  ASSERT_EQ(knnOf(octree, {1, 2, 3}, 16).size(), 16u);
  for (const auto& n : knnOf(octree, {1, 2, 3}, 16)) EXPECT_EQ(n.squaredDistanceM2, 0.0f);
  EXPECT_EQ(radiusOf(octree, {1, 2, 3}, 0.0f).size(), 40000u);
  EXPECT_EQ(radiusOf(octree, {1, 2, 3.5f}, 0.5f).size(), 40001u);
  EXPECT_EQ(knnOf(octree, {1, 2, 5}, 1)[0].id, 40000u);
}

TEST(KdTree, LeavesOutNonFinitePoints) {
  core::PointCloud c;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  c.positions = {{0, 0, 0}, {nan, 0, 0}, {1, 0, 0}, {0, inf, 0}, {2, 0, 0}};
  KdTree tree(c);
  EXPECT_EQ(tree.pointCount(), 5u);
  EXPECT_EQ(tree.indexedCount(), 3u);
  const auto all = tree.knn({0, 0, 0}, 10);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].id, 0u);
  EXPECT_EQ(all[1].id, 2u);
  EXPECT_EQ(all[2].id, 4u);
  auto order = tree.leafOrder();
  std::sort(order.begin(), order.end());
  EXPECT_EQ(order, (std::vector<std::uint32_t>{0, 2, 4}));
  const auto fromOctree = knnOf(Octree(c), {0, 0, 0}, 10);  // the octree holds them, never answers them
  ASSERT_EQ(fromOctree.size(), 3u);
  EXPECT_EQ(fromOctree[0].id, 0u);
  EXPECT_EQ(fromOctree[1].id, 2u);
  EXPECT_EQ(fromOctree[2].id, 4u);
}

// Non-finite points sit in the octree's corner cells (their codes are 0 or the last), and may
// leave a box without bounds: a walk of knnNear over a cloud strewn with them still finds what
// brute force finds among the finite ones.
TEST(KdTree, KnnNearAmongNonFinitePoints) {
  core::PointCloud c = test::makeRandomCloud(4000, 21, false);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 40; ++i) {
    c.positions.push_back({nan, 0, 0});
    c.positions.push_back({0, -inf, 0});
    c.positions.push_back({inf, inf, inf});
  }
  const AlongCase along = growthLikeCase(c, 21, 800, 16);
  for (std::uint32_t leaf : {64u, 4u}) {
    checkNearAgainstBruteForce(c, Octree(c, leaf), 21, 400);
    checkAlong(c, Octree(c, leaf), along, 21);
  }
}

// A grid whose points lie on the octree's cell faces (the cube is 16 m a side, the points 1 m
// apart), so each ball a search starts from touches the faces it is tested against.
TEST(KdTree, KnnNearOnCellFaces) {
  core::PointCloud c;
  for (int x = 0; x <= 16; ++x) {
    for (int y = 0; y <= 16; ++y) {
      for (int z = 0; z <= 4; ++z) c.positions.push_back({float(x), float(y), float(z)});
    }
  }
  const AlongCase along = growthLikeCase(c, 3, 800, 16);
  for (std::uint32_t leaf : {64u, 8u, 1u}) {
    checkNearAgainstBruteForce(c, Octree(c, leaf), 3, 400);
    checkAlong(c, Octree(c, leaf), along, 3);
  }
}

// A walk from a fine grid (1 cm) onto a coarse one (10 cm) beside it, and back: each query's box is
// sized by the last query's 16th distance, so the first coarse queries' 16th lie beyond their box's
// walls and must be answered otherwise; then one query in five off the surface, 5 cm above it.
TEST(KdTree, KnnAlongWhereTheDensityChanges) {
  core::PointCloud c;
  for (int x = 0; x < 100; ++x) {
    for (int y = 0; y < 60; ++y)
      c.positions.push_back({0.01f * static_cast<float>(x), 0.01f * static_cast<float>(y), 0});
  }
  for (int x = 0; x < 20; ++x) {
    for (int y = 0; y < 6; ++y)
      c.positions.push_back({1.0f + 0.1f * static_cast<float>(x), 0.1f * static_cast<float>(y), 0});
  }
  std::vector<Eigen::Vector3f> sequence;
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < 300; ++i) {
      const float step = 0.01f * static_cast<float>(i);
      const float x = pass == 0 ? step : 3.0f - step;
      sequence.emplace_back(x, 0.3f, i % 5 == 4 ? 0.05f : 0.0f);
    }
  }
  const AlongCase along = alongCase(c, std::move(sequence), 16);
  for (std::uint32_t leaf : {64u, 8u}) checkAlong(c, Octree(c, leaf), along, 5);
}

// The hint is the path from the root to a leaf, each node a child of the one before, and on a
// surface walked a step at a time the searches start below the root.
TEST(KdTree, OctreeHintIsAPathToALeaf) {
  const auto cloud = test::makeRandomCloud(50000, 4, false);
  const Octree octree(cloud, 8);
  SearchHint hint;
  std::vector<std::uint32_t> ids(16);
  std::vector<float> d(16);
  const core::Vec3f& p = cloud.positions[123];
  const Eigen::Vector3f q(p.x, p.y, p.z);
  ASSERT_EQ(octree.knnNear(q, 16, kNoBound, ids.data(), d.data(), hint), 16u);
  ASSERT_GE(hint.length, 3u);
  const auto nodes = octree.nodes();
  EXPECT_EQ(hint.path[0], 0u);
  for (std::size_t j = 1; j < hint.length; ++j) {
    const Octree::Node& parent = nodes[hint.path[j - 1]];
    EXPECT_GE(hint.path[j], parent.firstChild);
    EXPECT_LT(hint.path[j], parent.firstChild + parent.childCount);
  }
  EXPECT_TRUE(nodes[hint.path[hint.length - 1]].isLeaf());
  // A query at the same point with a bound of its own 16th distance: the ball is small, so its
  // search starts at a node below the root and keeps that part of the path.
  const float kth = *std::max_element(d.begin(), d.end());
  const SearchHint before = hint;
  ASSERT_EQ(octree.knnNear(q, 16, std::nextafter(kth, kNoBound), ids.data(), d.data(), hint), 16u);
  EXPECT_GE(hint.length, 2u);
  EXPECT_EQ(hint.path[1], before.path[1]);
}

// The build runs in parallel, but the tree (and so the order of equal-distance answers) must not
// depend on how the tasks were scheduled.
TEST(KdTree, BuildIsDeterministic) {
  const auto cloud = test::makeRandomCloud(120000, 9, false);
  const KdTree a(cloud), b(cloud);
  const auto order = a.leafOrder();
  EXPECT_EQ(order, b.leafOrder());
  auto sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);  // each point once
}

// knnOfIndexed against brute force, for the points of ranks [begin, end): each visited once, in
// rank order, with the same sorted distances as brute force and positions matching the ids.
void checkBatchedKnn(const core::PointCloud& cloud, std::size_t k, std::size_t begin, std::size_t end,
                     std::size_t bruteEvery, float floorM = 0) {
  const KdTree tree(cloud);
  const auto order = tree.leafOrder();
  std::size_t rank = begin;
  tree.knnOfIndexed(
      begin, end, k, floorM, 0,
      [&](std::uint32_t id, std::span<const Neighbour> near, std::span<const core::Vec3f> positions) {
        ASSERT_LT(rank, order.size());
        EXPECT_EQ(id, order[rank]);
        ASSERT_EQ(near.size(), positions.size());
        for (std::size_t j = 0; j < near.size(); ++j) EXPECT_EQ(positions[j], cloud.positions[near[j].id]);
        if (rank % bruteEvery == 0) {
          std::vector<Neighbour> sorted(near.begin(), near.end());
          std::sort(sorted.begin(), sorted.end(),
                    [](const auto& a, const auto& b) { return a.squaredDistanceM2 < b.squaredDistanceM2; });
          const auto& p = cloud.positions[id];
          auto expected = bruteKnn(cloud, {p.x, p.y, p.z}, k);
          if (floorM > 0 && expected.size() == k && expected.back().squaredDistanceM2 <= floorM * floorM) {
            expected = bruteKnn(cloud, {p.x, p.y, p.z}, bruteRadius(cloud, {p.x, p.y, p.z}, floorM).size());
          }
          expectSameKnn(sorted, expected);
        }
        ++rank;
      });
  EXPECT_EQ(rank, std::min(end, order.size()));
}

TEST(KdTree, BatchedKnnMatchesBruteForce) {
  checkBatchedKnn(test::makeRandomCloud(4000, 21, false), 16, 0, 4000, 1);
  checkBatchedKnn(test::makeRandomCloud(4000, 22, false), 5, 0, 4000, 3);
  checkBatchedKnn(test::makeRandomCloud(4000, 23, false), 40, 0, 4000, 7);
  checkBatchedKnn(test::makeRandomCloud(4000, 24, false), 16, 1003, 2950, 1);  // ranges cut leaves
  checkBatchedKnn(test::makeRandomCloud(10, 25, false), 16, 0, 10, 1);         // fewer points than k
}

// With a density floor: where the k nearest lie within it, every point within it instead.
TEST(KdTree, BatchedKnnWithAFloorMatchesBruteForce) {
  const auto cloud = test::makeRandomCloud(4000, 26, false);
  const KdTree tree(cloud);
  const auto& p = cloud.positions[0];
  const float kth = std::sqrt(tree.knn({p.x, p.y, p.z}, 16).back().squaredDistanceM2);
  for (float floor : {0.5f * kth, 1.5f * kth, 4.0f * kth}) checkBatchedKnn(cloud, 16, 0, 4000, 3, floor);
}

// Density that jumps between neighbouring leaves (the reach learnt on one leaf is then wrong for
// the next), outliers, and coincident points.
TEST(KdTree, BatchedKnnMatchesBruteForceWhereDensityJumps) {
  core::PointCloud c;
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 6000; ++i) c.positions.push_back({u(rng), u(rng), 0.0f});                 // sparse sheet
  for (int i = 0; i < 6000; ++i) c.positions.push_back({0.5f + 0.01f * u(rng), u(rng), 0.0f});  // dense strip in it
  for (int i = 0; i < 30; ++i) c.positions.push_back({100 * u(rng), 100 * u(rng), 100 * u(rng)});
  c.positions.insert(c.positions.end(), 300, core::Vec3f{0.25f, 0.25f, 0.0f});
  checkBatchedKnn(c, 16, 0, c.pointCount(), 5);
}

// Balls far larger than the limit come thinned: at least k points, all from the ball, each once,
// and far fewer than the whole ball.
TEST(KdTree, BatchedKnnThinsLargeBalls) {
  core::PointCloud c;
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 60000; ++i) c.positions.push_back({u(rng), u(rng), 0.001f * u(rng)});  // 60 000 a m²
  const KdTree tree(c);
  const float floorM = 0.05f;  // about 470 points a ball
  std::size_t visited = 0, thinned = 0, checked = 0;
  tree.knnOfIndexed(0, tree.indexedCount(), 16, floorM, 32,
                    [&](std::uint32_t id, std::span<const Neighbour> near, std::span<const core::Vec3f>) {
                      ASSERT_GE(near.size(), 16u);
                      if (visited++ % 20 != 0) return;
                      const auto& p = c.positions[id];
                      const auto ball = bruteRadius(c, {p.x, p.y, p.z}, floorM);
                      std::vector<std::uint32_t> ids;
                      for (const auto& n : near) {
                        EXPECT_LE(n.squaredDistanceM2, floorM * floorM);
                        ids.push_back(n.id);
                      }
                      std::sort(ids.begin(), ids.end());
                      EXPECT_TRUE(std::adjacent_find(ids.begin(), ids.end()) == ids.end());
                      EXPECT_TRUE(std::includes(ball.begin(), ball.end(), ids.begin(), ids.end()));
                      if (near.size() < ball.size() / 4) ++thinned;
                      ++checked;
                    });
  EXPECT_EQ(visited, c.pointCount());
  EXPECT_GT(thinned, checked / 2);  // most balls came thinned
}

TEST(KdTree, WorkedExampleFromTheHeader) {
  core::PointCloud c;
  c.positions = {{0, 0, 0}, {1, 0, 0}, {5, 0, 0}};
  KdTree tree(c);
  const auto n = tree.knn({0.9f, 0, 0}, 2);
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[0].id, 1u);
  EXPECT_EQ(n[1].id, 0u);
  EXPECT_NEAR(n[0].squaredDistanceM2, 0.01f, 1e-6f);
  EXPECT_EQ(tree.knn({0, 0, 0}, 10).size(), 3u);       // fewer points than k
  EXPECT_EQ(tree.radius({0, 0, 0}, 1.0f).size(), 2u);  // the boundary point counts
}

TEST(KdTree, EmptyCloudAnswersNothing) {
  core::PointCloud c;
  KdTree tree(c);
  EXPECT_TRUE(tree.knn({0, 0, 0}, 4).empty());
  EXPECT_TRUE(tree.radius({0, 0, 0}, 1.0f).empty());
}

}  // namespace
}  // namespace pcan::spatial

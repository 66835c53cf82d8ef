#include "spatial/kd_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "io/ply/ply_reader.h"
#include "support/test_support.h"

namespace pcan::spatial {
namespace {

float squaredDistance(const core::Vec3f& p, const Eigen::Vector3f& q) {
  const float dx = p.x - q.x(), dy = p.y - q.y(), dz = p.z - q.z();
  return dx * dx + dy * dy + dz * dz;
}

// Brute force: every point's distance, sorted.
std::vector<Neighbour> bruteKnn(const core::PointCloud& c, const Eigen::Vector3f& q, std::size_t k) {
  std::vector<Neighbour> all(c.pointCount());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = {i, squaredDistance(c.positions[i], q)};
  std::sort(all.begin(), all.end(),
            [](const auto& a, const auto& b) { return a.squaredDistanceM2 < b.squaredDistanceM2; });
  all.resize(std::min(k, all.size()));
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

void checkAgainstBruteForce(const core::PointCloud& cloud, std::uint32_t seed, float radiusM) {
  KdTree tree(cloud);
  ASSERT_EQ(tree.pointCount(), cloud.pointCount());
  const auto [lo, hi] = cloud.localBounds();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int n = 0; n < 200; ++n) {
    // Half the queries on data points, half anywhere in the bounds.
    Eigen::Vector3f q;
    if (n % 2 == 0) {
      const auto& p = cloud.positions[rng() % cloud.pointCount()];
      q = {p.x, p.y, p.z};
    } else {
      q = lo + (hi - lo).cwiseProduct(Eigen::Vector3f(u(rng), u(rng), u(rng)));
    }
    expectSameKnn(tree.knn(q, 16), bruteKnn(cloud, q, 16));
    auto found = tree.radius(q, radiusM);
    std::vector<std::uint32_t> ids;
    for (const auto& f : found) ids.push_back(f.id);
    EXPECT_TRUE(std::is_sorted(found.begin(), found.end(),
                               [](const auto& a, const auto& b) { return a.squaredDistanceM2 < b.squaredDistanceM2; }));
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(ids, bruteRadius(cloud, q, radiusM)) << "query " << n << ", seed " << seed;
  }
}

TEST(KdTree, MatchesBruteForceOnRandomClouds) {
  for (std::uint32_t seed : {1u, 2u, 3u}) checkAgainstBruteForce(test::makeRandomCloud(5000, seed, false), seed, 8.0f);
}

TEST(KdTree, MatchesBruteForceOnARealScan) {
  // Open3D's indoor RGB-D fragment (PROVENANCE.md): 64 365 points, dense surfaces.
  auto d = io::readPly(test::sharedData("ply/open3d-frag115-binary-le-mesh-normals-rgb.ply"));
  ASSERT_TRUE(d.ok());
  checkAgainstBruteForce(d.value().cloud, 7, 0.05f);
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

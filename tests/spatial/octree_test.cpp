#include "spatial/octree.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include "io/dataset_io.h"
#include "io/ply/ply_reader.h"
#include "support/test_support.h"

namespace pcan::spatial {
namespace {

Eigen::Vector3f positionOf(const core::PointCloud& cloud, std::size_t id) {
  const core::Vec3f& p = cloud.positions[id];
  return {p.x, p.y, p.z};
}

// ---- reference answers --------------------------------------------------------------------

template <class Shape>
std::vector<std::uint32_t> bruteForce(const core::PointCloud& cloud, const Shape& shape) {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    if (shape.contains(positionOf(cloud, i))) ids.push_back(i);
  }
  return ids;
}

template <class Shape>
using Query = void (Octree::*)(const Shape&, std::vector<std::uint32_t>&) const;

// Runs the query into a buffer holding stale ids (it must clear them) and returns its ids sorted.
template <class Shape>
std::vector<std::uint32_t> sortedAnswer(const Octree& tree, Query<Shape> query, const Shape& shape) {
  std::vector<std::uint32_t> out{12345, 7};
  (tree.*query)(shape, out);
  std::sort(out.begin(), out.end());
  return out;
}

// The order mortonOrder promises, computed the way the header describes it.
std::vector<std::uint32_t> referenceMortonOrder(const core::PointCloud& cloud) {
  const float inf = std::numeric_limits<float>::infinity();
  Eigen::Array3f lo = Eigen::Array3f::Constant(inf), hi = Eigen::Array3f::Constant(-inf);
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    const Eigen::Array3f p = positionOf(cloud, i).array();
    if (p.isFinite().all()) {
      lo = lo.min(p);
      hi = hi.max(p);
    }
  }
  const float side = (hi - lo).maxCoeff();
  const float cellsPerMetre = side > 0 ? static_cast<float>(1u << 21) / side : 0.0f;
  const auto cell = [&](float offset) -> std::uint32_t {
    const float c = offset * cellsPerMetre;
    return c >= 0 ? static_cast<std::uint32_t>(std::min(c, 2097151.0f)) : 0;
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    const Eigen::Array3f d = positionOf(cloud, i).array() - lo;
    keyed.emplace_back(mortonEncode(cell(d.x()), cell(d.y()), cell(d.z())), i);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order;
  for (const auto& [code, id] : keyed) order.push_back(id);
  return order;
}

// ---- clouds ----------------------------------------------------------------------------------

// Gaussian blobs of very different spreads, exact duplicates, a plane of equal z and far outliers:
// deep single-child chains, leaves at the maximum depth and zero-thickness boxes.
core::PointCloud makeClusteredCloud(std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const float spreads[] = {1e-4f, 1e-2f, 0.5f, 3.0f};
  core::PointCloud c;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t kind = rng() % 10;
    core::Vec3f p;
    if (kind < 6) {
      const float s = spreads[kind % 4];
      const float cx = 5.0f * static_cast<float>(kind);
      p = {cx + s * gauss(rng), s * gauss(rng), s * gauss(rng)};
    } else if (kind < 8 && !c.positions.empty()) {
      p = c.positions[rng() % c.positions.size()];  // an exact duplicate
    } else if (kind == 8) {
      p = {10.0f * u(rng), 10.0f * u(rng), 2.5f};
    } else {
      p = {1000.0f * u(rng), 1000.0f * u(rng), 1000.0f * u(rng)};
    }
    c.positions.push_back(p);
  }
  return c;
}

// Coordinates on a 0.25 m grid: many points lie exactly on query faces with grid coordinates.
core::PointCloud makeGridCloud(std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  core::PointCloud c;
  for (std::size_t i = 0; i < count; ++i) {
    c.positions.push_back({0.25f * static_cast<float>(rng() % 40), 0.25f * static_cast<float>(rng() % 40),
                           0.25f * static_cast<float>(rng() % 8)});
  }
  return c;
}

// ---- query shapes ------------------------------------------------------------------------------

Eigen::Matrix4f lookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target) {
  const Eigen::Vector3f f = (target - eye).normalized();
  const Eigen::Vector3f helper = std::abs(f.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  const Eigen::Vector3f r = f.cross(helper).normalized(), up = r.cross(f);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = r.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view.block<3, 1>(0, 3) = Eigen::Vector3f(-r.dot(eye), -up.dot(eye), f.dot(eye));
  return view;
}

// OpenGL's perspective projection (gluPerspective).
Eigen::Matrix4f perspective(float fovYRad, float aspect, float nearM, float farM) {
  const float t = 1.0f / std::tan(fovYRad / 2);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = -(farM + nearM) / (farM - nearM);
  m(2, 3) = -2 * farM * nearM / (farM - nearM);
  m(3, 2) = -1;
  return m;
}

// Random shapes around a cloud: half centred on data points (so their faces cut dense regions),
// corners and radii often taken from data points, so that points lie exactly on the boundary.
class ShapeMaker {
 public:
  ShapeMaker(const core::PointCloud& cloud, std::uint32_t seed) : m_cloud(cloud), m_rng(seed) {
    std::tie(m_lo, m_hi) = cloud.localBounds();
  }

  Eigen::Vector3f anyPoint() {
    if (m_rng() % 2 == 0) return positionOf(m_cloud, m_rng() % m_cloud.pointCount());
    const Eigen::Vector3f margin = 0.1f * (m_hi - m_lo);
    return (m_lo - margin) + (m_hi - m_lo + 2 * margin).cwiseProduct(Eigen::Vector3f{unit(), unit(), unit()});
  }
  float size() { return (m_hi - m_lo).maxCoeff() * std::pow(unit(), 3.0f); }  // mostly small

  Aabb box() {
    const Eigen::Vector3f a = anyPoint(), b = m_rng() % 3 == 0 ? anyPoint() : a + Eigen::Vector3f::Constant(size());
    return {a.cwiseMin(b), a.cwiseMax(b)};
  }
  Sphere sphere() {
    const Eigen::Vector3f c = anyPoint();
    if (m_rng() % 3 == 0) return {c, (anyPoint() - c).norm()};
    return {c, size()};
  }
  OrientedBox orientedBox() {
    const Eigen::Quaternionf q =
        Eigen::Quaternionf(Eigen::Vector4f{unit() - 0.5f, unit() - 0.5f, unit() - 0.5f, unit() - 0.5f}.normalized());
    return {anyPoint(), q.toRotationMatrix(), Eigen::Vector3f{size(), size(), size()}};
  }
  Frustum frustum() {
    const Eigen::Vector3f target = anyPoint();
    Eigen::Vector3f eye = anyPoint();
    if ((eye - target).norm() < 1e-3f) eye += Eigen::Vector3f::Constant(1.0f);
    const float fov = 0.05f + 2.5f * unit(), nearM = 0.01f + unit(), farM = nearM + 2 * size() + 0.1f;
    return Frustum::fromViewProjection(perspective(fov, 0.5f + unit(), nearM, farM) * lookAt(eye, target));
  }

 private:
  float unit() { return std::uniform_real_distribution<float>(0.0f, 1.0f)(m_rng); }

  const core::PointCloud& m_cloud;
  std::mt19937 m_rng;
  Eigen::Vector3f m_lo, m_hi;
};

// ---- checks ----------------------------------------------------------------------------------

void checkStructure(const Octree& tree, const core::PointCloud& cloud, const std::string& what) {
  SCOPED_TRACE(what);
  const std::size_t n = cloud.pointCount();
  ASSERT_EQ(tree.pointCount(), n);
  std::vector<std::uint32_t> seen(tree.order().begin(), tree.order().end());
  std::sort(seen.begin(), seen.end());
  std::vector<std::uint32_t> all(n);
  std::iota(all.begin(), all.end(), 0u);
  ASSERT_EQ(seen, all) << "every point exactly once in order()";

  const auto nodes = tree.nodes();
  ASSERT_EQ(tree.root().begin, 0u);
  ASSERT_EQ(tree.root().end, n);
  ASSERT_EQ(tree.root().depth, 0);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Octree::Node& node = nodes[i];
    ASSERT_TRUE(i == 0 || nodes[i - 1].depth <= node.depth) << "breadth first, node " << i;
    if (node.isLeaf()) {
      EXPECT_TRUE(node.pointCount() <= tree.maxPointsPerLeaf() || node.depth == Octree::kMaxDepth) << "node " << i;
    } else {
      EXPECT_GT(node.pointCount(), tree.maxPointsPerLeaf()) << "split although small enough, node " << i;
      ASSERT_LE(node.firstChild + node.childCount, nodes.size());
      ASSERT_LE(node.childCount, 8);
      std::uint32_t at = node.begin;
      for (std::uint32_t c = node.firstChild; c < node.firstChild + node.childCount; ++c) {
        EXPECT_EQ(nodes[c].begin, at) << "children partition their parent, node " << i;
        EXPECT_LT(nodes[c].begin, nodes[c].end) << "empty child, node " << c;
        EXPECT_EQ(nodes[c].depth, node.depth + 1);
        at = nodes[c].end;
        // Siblings are different octants of one cell: some axis separates their points.
        for (std::uint32_t d = node.firstChild; d < c; ++d) {
          const Aabb &a = nodes[c].bounds, &b = nodes[d].bounds;
          EXPECT_TRUE(((a.max.array() < b.min.array()) || (b.max.array() < a.min.array())).any())
              << "siblings " << c << " and " << d << " overlap";
        }
      }
      EXPECT_EQ(at, node.end) << "children partition their parent, node " << i;
    }
    // Bounds are tight: exactly the extremes of the node's points.
    if (node.pointCount() == 0) continue;
    Eigen::Vector3f lo = positionOf(cloud, tree.order()[node.begin]), hi = lo;
    for (std::uint32_t k = node.begin; k < node.end; ++k) {
      lo = lo.cwiseMin(positionOf(cloud, tree.order()[k]));
      hi = hi.cwiseMax(positionOf(cloud, tree.order()[k]));
    }
    EXPECT_EQ(node.bounds.min, lo) << "node " << i;
    EXPECT_EQ(node.bounds.max, hi) << "node " << i;
  }
}

// Returns how many points the shape holds.
template <class Shape>
std::size_t expectMatch(const Octree& tree, const core::PointCloud& cloud, Query<Shape> query, const Shape& shape,
                        const std::string& what) {
  const std::vector<std::uint32_t> expected = bruteForce(cloud, shape);
  EXPECT_EQ(sortedAnswer(tree, query, shape), expected) << what;
  return expected.size();
}

// Random queries of every shape against brute force; returns how many points they found in all,
// so that callers can tell the queries were not all empty.
std::size_t checkRandomQueries(const Octree& tree, const core::PointCloud& cloud, std::uint32_t seed, int rounds) {
  ShapeMaker make(cloud, seed);
  std::size_t found = 0;
  for (int r = 0; r < rounds; ++r) {
    const std::string what = "seed " + std::to_string(seed) + ", round " + std::to_string(r);
    found += expectMatch(tree, cloud, &Octree::boxQuery, make.box(), "box, " + what);
    found += expectMatch(tree, cloud, &Octree::sphereQuery, make.sphere(), "sphere, " + what);
    found += expectMatch(tree, cloud, &Octree::orientedBoxQuery, make.orientedBox(), "oriented box, " + what);
    found += expectMatch(tree, cloud, &Octree::frustumQuery, make.frustum(), "frustum, " + what);
  }
  return found;
}

// Queries holding everything, nothing, one point on their boundary, and zero-thickness ones.
void checkEdgeQueries(const Octree& tree, const core::PointCloud& cloud, std::uint32_t seed, int rounds) {
  const auto [lo, hi] = cloud.localBounds();
  const std::size_t n = cloud.pointCount();
  EXPECT_EQ(sortedAnswer(tree, &Octree::boxQuery, Aabb{lo, hi}).size(), n) << "the tight bounds hold everything";
  EXPECT_EQ(sortedAnswer(tree, &Octree::sphereQuery, Sphere{lo, 2 * (hi - lo).norm() + 1}).size(), n);
  const Eigen::Vector3f past = hi + Eigen::Vector3f::Constant(1.0f);
  EXPECT_TRUE(sortedAnswer(tree, &Octree::boxQuery, Aabb{past, past + Eigen::Vector3f::Ones()}).empty());
  EXPECT_TRUE(sortedAnswer(tree, &Octree::boxQuery, Aabb{hi, lo}).empty() || lo == hi) << "inverted box";
  EXPECT_TRUE(sortedAnswer(tree, &Octree::sphereQuery, Sphere{lo, -1.0f}).empty()) << "negative radius";

  std::mt19937 rng(seed);
  for (int r = 0; r < rounds; ++r) {
    const Eigen::Vector3f p = positionOf(cloud, rng() % n), q = positionOf(cloud, rng() % n);
    const std::string what = "seed " + std::to_string(seed) + ", round " + std::to_string(r);
    expectMatch(tree, cloud, &Octree::boxQuery, Aabb{p, p}, "zero-size box at a point, " + what);
    expectMatch(tree, cloud, &Octree::boxQuery, Aabb{p.cwiseMin(q), p.cwiseMax(q)}, "box between points, " + what);
    expectMatch(tree, cloud, &Octree::boxQuery, Aabb{{p.x(), lo.y(), lo.z()}, {p.x(), hi.y(), hi.z()}},
                "plane x = point, " + what);
    expectMatch(tree, cloud, &Octree::boxQuery, Aabb{{lo.x(), lo.y(), p.z()}, hi}, "face through a point, " + what);
    expectMatch(tree, cloud, &Octree::sphereQuery, Sphere{p, 0.0f}, "zero radius at a point, " + what);
    expectMatch(tree, cloud, &Octree::sphereQuery, Sphere{p, (q - p).norm()}, "point on the sphere, " + what);
    expectMatch(tree, cloud, &Octree::orientedBoxQuery, OrientedBox{p, Eigen::Matrix3f::Identity(), q - q},
                "zero-size oriented box at a point, " + what);
    expectMatch(tree, cloud, &Octree::orientedBoxQuery,
                OrientedBox{(p + q) / 2, Eigen::Matrix3f::Identity(), ((q - p) / 2).cwiseAbs()},
                "axis-aligned oriented box between points, " + what);
    const Frustum through = Frustum::fromViewProjection(perspective(1.0f, 1.0f, 0.1f, 1e4f) *
                                                        lookAt(p + Eigen::Vector3f(0.5f, 0.3f, 2.0f), p));
    expectMatch(tree, cloud, &Octree::frustumQuery, through, "frustum aimed at a point, " + what);
  }
}

void checkCloud(const core::PointCloud& cloud, std::uint32_t seed, const std::string& what) {
  for (const std::uint32_t leaf : {1u, 8u, Octree::kDefaultMaxPointsPerLeaf, 1000u}) {
    const Octree tree(cloud, leaf);
    checkStructure(tree, cloud, what + ", leaf " + std::to_string(leaf));
    if (leaf == 8u || leaf == Octree::kDefaultMaxPointsPerLeaf) {
      EXPECT_GT(checkRandomQueries(tree, cloud, seed, 30), 0u) << what;
      checkEdgeQueries(tree, cloud, seed, 8);
    }
  }
}

// ---- tests -----------------------------------------------------------------------------------

TEST(Octree, MortonEncodeInterleavesTheBitsOfXYZ) {
  EXPECT_EQ(mortonEncode(1, 0, 0), 1u);
  EXPECT_EQ(mortonEncode(0, 1, 0), 2u);
  EXPECT_EQ(mortonEncode(0, 0, 1), 4u);
  EXPECT_EQ(mortonEncode(2, 0, 0), 8u);
  EXPECT_EQ(mortonEncode(0x1fffff, 0x1fffff, 0x1fffff), (std::uint64_t{1} << 63) - 1);
  EXPECT_EQ(mortonEncode(0xffe00000u, 0, 0), 0u) << "bits above 21 are ignored";
  std::mt19937 rng(3);
  for (int r = 0; r < 1000; ++r) {
    const std::uint32_t x = rng() & 0x1fffff, y = rng() & 0x1fffff, z = rng() & 0x1fffff;
    std::uint64_t expected = 0;
    for (int b = 0; b < 21; ++b) {
      expected |= std::uint64_t{(x >> b) & 1} << (3 * b) | std::uint64_t{(y >> b) & 1} << (3 * b + 1) |
                  std::uint64_t{(z >> b) & 1} << (3 * b + 2);
    }
    EXPECT_EQ(mortonEncode(x, y, z), expected) << x << " " << y << " " << z;
  }
}

TEST(Octree, MortonOrderOfTheCubeCornersIsXThenYThenZ) {
  core::PointCloud c;
  c.positions = {{1, 1, 1}, {0, 0, 1}, {1, 0, 0}, {0, 1, 1}, {0, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 1, 0}};
  const auto order = mortonOrder(c);
  const std::vector<std::uint32_t> expected{4, 2, 7, 5, 1, 6, 3, 0};
  EXPECT_EQ(std::vector<std::uint32_t>(order.begin(), order.end()), expected);
}

// The tree's order is the Morton order but within leaves: each leaf's range holds the same ids.
void expectSameLeafContents(const Octree& tree, const std::vector<std::uint32_t>& morton) {
  for (const Octree::Node& node : tree.nodes()) {
    if (!node.isLeaf()) continue;
    std::vector<std::uint32_t> a(tree.order().begin() + node.begin, tree.order().begin() + node.end);
    std::vector<std::uint32_t> b(morton.begin() + node.begin, morton.begin() + node.end);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ASSERT_EQ(a, b) << "leaf [" << node.begin << ", " << node.end << ")";
  }
}

TEST(Octree, MortonOrderMatchesAReferenceSortAndTheTreeOrder) {
  // 300 k points, most in one tiny blob: a run far longer than a parallel radix pass needs.
  const core::PointCloud clustered = makeClusteredCloud(300'000, 11);
  const auto order = mortonOrder(clustered);
  const std::vector<std::uint32_t> reference = referenceMortonOrder(clustered);
  EXPECT_EQ(std::vector<std::uint32_t>(order.begin(), order.end()), reference);
  for (const std::uint32_t leaf : {1u, 5u, Octree::kDefaultMaxPointsPerLeaf, 500u}) {
    expectSameLeafContents(Octree(clustered, leaf), reference);
  }
  for (std::uint32_t seed : {1u, 2u}) {
    const core::PointCloud uniform = test::makeRandomCloud(100'000, seed, false);
    const auto uniformOrder = mortonOrder(uniform);
    EXPECT_EQ(std::vector<std::uint32_t>(uniformOrder.begin(), uniformOrder.end()), referenceMortonOrder(uniform))
        << "seed " << seed;
  }
}

TEST(Octree, MatchesBruteForceOnUniformClouds) {
  for (std::uint32_t seed : {1u, 2u, 3u}) checkCloud(test::makeRandomCloud(5000, seed, false), seed, "uniform");
}

TEST(Octree, MatchesBruteForceOnClusteredClouds) {
  for (std::uint32_t seed : {4u, 5u, 6u}) checkCloud(makeClusteredCloud(5000, seed), seed, "clustered");
}

TEST(Octree, MatchesBruteForceOnGridCloudsWithPointsOnQueryFaces) {
  for (std::uint32_t seed : {7u, 8u}) {
    const core::PointCloud cloud = makeGridCloud(5000, seed);
    checkCloud(cloud, seed, "grid");
    const Octree tree(cloud, 16);
    std::mt19937 rng(seed);
    for (int r = 0; r < 60; ++r) {  // faces on grid planes, often zero thickness
      const auto g = [&](std::uint32_t cells) { return 0.25f * static_cast<float>(rng() % cells); };
      const Eigen::Vector3f a{g(40), g(40), g(8)}, b{g(40), g(40), g(8)};
      expectMatch(tree, cloud, &Octree::boxQuery, Aabb{a.cwiseMin(b), a.cwiseMax(b)}, "grid box " + std::to_string(r));
      expectMatch(tree, cloud, &Octree::sphereQuery, Sphere{a, g(12)}, "grid sphere " + std::to_string(r));
    }
  }
}

TEST(Octree, MatchesBruteForceOnARealScan) {
  PCAN_REQUIRE_SHARED_DATA();
  // Open3D's indoor RGB-D fragment (PROVENANCE.md): 64 365 points on dense surfaces.
  auto d = io::readPly(test::sharedData("ply/open3d-frag115-binary-le-mesh-normals-rgb.ply"));
  ASSERT_TRUE(d.ok());
  const core::PointCloud& cloud = d.value().cloud;
  const Octree tree(cloud);
  checkStructure(tree, cloud, "frag115");
  EXPECT_GT(checkRandomQueries(tree, cloud, 9, 20), 0u);
  checkEdgeQueries(tree, cloud, 9, 6);
}

// The same on the scan that ships with the repository, so a clone without the corpus still checks
// a real scan's structure.
TEST(Octree, MatchesBruteForceOnTheBundledSampleScan) {
  auto d = io::readDataset({PCAN_SAMPLE_PTX});
  ASSERT_TRUE(d.ok()) << d.error().describe();
  const core::PointCloud& cloud = d.value().cloud;
  const Octree tree(cloud);
  checkStructure(tree, cloud, "two-scan-room");
  EXPECT_GT(checkRandomQueries(tree, cloud, 9, 20), 0u);
  checkEdgeQueries(tree, cloud, 9, 6);
}

TEST(Octree, WorkedExampleFromTheHeader) {
  core::PointCloud c;
  c.positions = {{0, 0, 0}, {1, 0, 0}, {5, 0, 0}};
  const Octree tree(c);
  EXPECT_EQ(sortedAnswer(tree, &Octree::boxQuery, Aabb{{0, 0, 0}, {1, 1, 1}}), (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(sortedAnswer(tree, &Octree::sphereQuery, Sphere{{5, 0, 0}, 4}), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(tree.nodes().size(), 1u) << "three points fit one leaf";
}

TEST(Octree, EmptyCloudHasAnEmptyRootAndAnswersNothing) {
  const core::PointCloud c;
  const Octree tree(c);
  ASSERT_EQ(tree.nodes().size(), 1u);
  EXPECT_EQ(tree.root().pointCount(), 0u);
  EXPECT_TRUE(tree.root().isLeaf());
  EXPECT_TRUE(tree.order().empty());
  EXPECT_TRUE(mortonOrder(c).empty());
  const Aabb everywhere{Eigen::Vector3f::Constant(-1e30f), Eigen::Vector3f::Constant(1e30f)};
  EXPECT_TRUE(sortedAnswer(tree, &Octree::boxQuery, everywhere).empty());
  EXPECT_TRUE(sortedAnswer(tree, &Octree::sphereQuery, Sphere{{0, 0, 0}, 1e30f}).empty());
}

TEST(Octree, IdenticalPointsShareOneLeafAtTheMaximumDepth) {
  core::PointCloud c;
  c.positions.assign(1000, core::Vec3f{1.5f, -2.0f, 3.0f});
  const Octree tree(c, 10);
  checkStructure(tree, c, "identical");
  // One chain of single children down to the only leaf, which holds all 1000 points.
  ASSERT_EQ(tree.nodes().size(), static_cast<std::size_t>(Octree::kMaxDepth) + 1);
  const Octree::Node& leaf = tree.nodes().back();
  EXPECT_TRUE(leaf.isLeaf());
  EXPECT_EQ(leaf.depth, Octree::kMaxDepth);
  EXPECT_EQ(leaf.pointCount(), 1000u);
  std::vector<std::uint32_t> ids(1000);
  std::iota(ids.begin(), ids.end(), 0u);
  const auto morton = mortonOrder(c);
  EXPECT_TRUE(std::equal(ids.begin(), ids.end(), morton.begin(), morton.end())) << "ties stay in id order";
  EXPECT_EQ(sortedAnswer(tree, &Octree::sphereQuery, Sphere{{1.5f, -2.0f, 3.0f}, 0.0f}), ids);
  EXPECT_TRUE(sortedAnswer(tree, &Octree::boxQuery, Aabb{{1.6f, -3, 2}, {2, 0, 4}}).empty());
}

TEST(Octree, ZeroPointsPerLeafCountsAsOne) {
  const core::PointCloud c = test::makeRandomCloud(500, 12, false);
  const Octree tree(c, 0);
  EXPECT_EQ(tree.maxPointsPerLeaf(), 1u);
  checkStructure(tree, c, "leaf 0");
}

TEST(Octree, NonFinitePositionsNeitherCrashNorHideFinitePoints) {
  const core::PointCloud finite = test::makeRandomCloud(4000, 13, false);
  core::PointCloud c = finite;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<bool> isFinite(c.pointCount(), true);
  for (std::uint32_t i = 0; i < c.pointCount(); i += 37) {
    c.positions[i] =
        i % 3 == 0 ? core::Vec3f{nan, 0, 0} : (i % 3 == 1 ? core::Vec3f{inf, 1, 2} : core::Vec3f{0, -inf, nan});
    isFinite[i] = false;
  }
  const Octree tree(c);
  std::vector<std::uint32_t> seen(tree.order().begin(), tree.order().end());
  std::sort(seen.begin(), seen.end());
  EXPECT_TRUE(std::adjacent_find(seen.begin(), seen.end()) == seen.end() && seen.size() == c.pointCount());
  // Every finite point the shape holds is found; anything more is a non-finite point.
  ShapeMaker make(finite, 13);
  for (int r = 0; r < 100; ++r) {
    const Aabb box = make.box();
    const std::vector<std::uint32_t> found = sortedAnswer(tree, &Octree::boxQuery, box);
    const std::vector<std::uint32_t> expected = bruteForce(c, box);
    EXPECT_TRUE(std::includes(found.begin(), found.end(), expected.begin(), expected.end())) << "round " << r;
    for (std::uint32_t id : found) EXPECT_TRUE(!isFinite[id] || box.contains(positionOf(c, id))) << id;
  }
}

TEST(Octree, PointsOnAFrustumPlaneAreDecidedAsContainsDecides) {
  // Pairs (p, p + 1 cm along (1,1,1)) with p rounded onto an oblique plane: each pair is a leaf
  // whose box touches the plane at p, where node test and point test round differently.
  const Eigen::Vector3f normal = Eigen::Vector3f(1, 2, 3).normalized();
  const float offset = -40.0f;
  Frustum f;
  f.planes = {Eigen::Vector4f(normal.x(), normal.y(), normal.z(), offset),
              Eigen::Vector4f(1, 0, 0, 1e3f),
              Eigen::Vector4f(-1, 0, 0, 1e3f),
              Eigen::Vector4f(0, 1, 0, 1e3f),
              Eigen::Vector4f(0, -1, 0, 1e3f),
              Eigen::Vector4f(0, 0, 1, 1e3f)};
  std::mt19937 rng(15);
  std::uniform_real_distribution<float> u(0.0f, 100.0f);
  core::PointCloud c;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3f q{u(rng), u(rng), u(rng)};
    const Eigen::Vector3f p = q - (normal.dot(q) + offset) * normal;
    c.positions.push_back({p.x(), p.y(), p.z()});
    c.positions.push_back({p.x() + 0.01f, p.y() + 0.01f, p.z() + 0.01f});
  }
  const Octree tree(c, 2);
  const std::size_t found = expectMatch(tree, c, &Octree::frustumQuery, f, "plane pairs");
  EXPECT_GT(found, 4000u);
  EXPECT_LT(found, 8000u) << "some points on the plane round to outside";
}

TEST(Frustum, WorkedExampleFromTheHeader) {
  const Frustum f = Frustum::fromViewProjection(perspective(1.0f, 1.0f, 0.1f, 100.0f));
  EXPECT_TRUE(f.contains({0, 0, -5}));
  EXPECT_FALSE(f.contains({0, 0, 5}));
  EXPECT_FALSE(f.contains({0, 0, -200}));
  EXPECT_FALSE(f.contains({0, 0, -0.05f})) << "before the near plane";
  for (const Eigen::Vector4f& plane : f.planes) EXPECT_NEAR(plane.head<3>().norm(), 1.0f, 1e-6f);
  EXPECT_NEAR(f.planes[4].head<3>().dot(Eigen::Vector3f(0, 0, -5)) + f.planes[4][3], 4.9f, 1e-4f)
      << "the near plane gives metres";
}

TEST(Frustum, FromViewProjectionAgreesWithTheClipVolume) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f);
  const Eigen::Matrix4f vp = perspective(0.9f, 1.6f, 0.5f, 30.0f) * lookAt({3, -4, 2}, {-1, 2, 0.5f});
  const Frustum f = Frustum::fromViewProjection(vp);
  int inside = 0, compared = 0;
  for (int r = 0; r < 20000; ++r) {
    const Eigen::Vector3f p{u(rng), u(rng), u(rng)};
    const Eigen::Vector4f clip = vp * p.homogeneous();
    const float w = clip.w();
    const bool isInClip = (clip.head<3>().array().abs() <= w).all();
    float nearestPlane = std::numeric_limits<float>::infinity();  // skip points rounding could flip
    for (const Eigen::Vector4f& plane : f.planes) {
      nearestPlane = std::min(nearestPlane, std::abs(plane.head<3>().dot(p) + plane[3]));
    }
    if (nearestPlane < 1e-3f) continue;
    ++compared;
    inside += isInClip;
    EXPECT_EQ(f.contains(p), isInClip) << p.transpose();
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(compared - inside, 100);
}

}  // namespace
}  // namespace pcan::spatial

#include "selection/shape_selection.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <random>

#include "core/point_flags.h"
#include "selection/combine.h"
#include "selection/sort_ids.h"

namespace pcan::selection {
namespace {

// A cloud far from the global origin (georeferenced-like), so the global-to-local step matters.
core::PointCloud makeCloud(std::size_t n, std::uint32_t seed) {
  core::PointCloud c;
  c.origin = {636900.0, 849100.0, 430.0};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  for (std::size_t i = 0; i < n; ++i) c.positions.push_back({u(rng), u(rng), 0.3f * u(rng)});
  return c;
}

Eigen::Vector3d globalOf(const core::PointCloud& c, std::size_t i) {
  const auto& p = c.positions[i];
  return c.origin + Eigen::Vector3d(p.x, p.y, p.z);
}

TEST(ShapeSelection, SphereBoxAndOrientedBoxMatchBruteForceInTheGlobalFrame) {
  const core::PointCloud c = makeCloud(20000, 1);
  const spatial::Octree tree(c);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-8.0, 8.0), size(0.5, 4.0), angle(0, 6.283);
  for (int q = 0; q < 30; ++q) {
    const Eigen::Vector3d centre = c.origin + Eigen::Vector3d(u(rng), u(rng), 0.2 * u(rng));
    const double r = size(rng);
    const Eigen::Vector3d half(size(rng), size(rng), size(rng));
    const Eigen::Matrix3d axes = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
    std::vector<std::uint32_t> sphere, box, obb;
    for (std::uint32_t i = 0; i < c.pointCount(); ++i) {
      const Eigen::Vector3d p = globalOf(c, i);
      // Points within 1e-4 m of a surface may go either way (float offsets); none are that close
      // in practice, and the checks below would show it.
      if ((p - centre).norm() <= r) sphere.push_back(i);
      if (((p - centre).array().abs() <= half.array()).all()) box.push_back(i);
      if (((axes.transpose() * (p - centre)).array().abs() <= half.array()).all()) obb.push_back(i);
    }
    EXPECT_EQ(selectSphere(tree, c, centre, r), sphere) << q;
    EXPECT_EQ(selectBox(tree, c, centre - half, centre + half), box) << q;
    EXPECT_EQ(selectOrientedBox(tree, c, centre, axes, half), obb) << q;
  }
}

TEST(ShapeSelection, DegenerateShapesSelectNothing) {
  const core::PointCloud c = makeCloud(1000, 3);
  const spatial::Octree tree(c);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(selectSphere(tree, c, c.origin, -1).empty());
  EXPECT_TRUE(selectSphere(tree, c, c.origin, nan).empty());
  EXPECT_TRUE(selectSphere(tree, c, {nan, 0, 0}, 5).empty());
  EXPECT_TRUE(selectBox(tree, c, c.origin + Eigen::Vector3d(1, 1, 1), c.origin).empty());  // min > max
  const core::PointCloud empty;
  const spatial::Octree none(empty);
  EXPECT_TRUE(selectSphere(none, empty, {0, 0, 0}, 100).empty());
}

TEST(SortIds, MatchesStdSortSmallAndLarge) {
  std::mt19937 rng(7);
  for (std::size_t n : {0u, 5u, 4095u, 4096u, 100000u}) {
    for (std::uint32_t range : {100u, 5000000u, 4294967295u}) {
      std::vector<std::uint32_t> ids(n);
      for (auto& id : ids) id = static_cast<std::uint32_t>(rng() % (std::uint64_t{range} + 1));
      auto expected = ids;
      std::sort(expected.begin(), expected.end());
      sortIds(ids);
      EXPECT_EQ(ids, expected) << n << " ids below " << range;
    }
  }
}

// Unique ids sorted by the thread's flags when they are many against the universe, and by the
// other sorts when few: the same order as std::sort either way, and the flags come back clear.
TEST(SortIds, UniqueIdsSortLikeStdSortDenseOrSparse) {
  std::mt19937 rng(11);
  for (const std::size_t universe : {std::size_t{5000}, std::size_t{1'000'000}}) {
    for (const std::size_t n : {std::size_t{10}, std::size_t{5000}, std::size_t{40'000}}) {
      if (n > universe) continue;
      std::vector<std::uint32_t> all(universe);
      std::iota(all.begin(), all.end(), 0u);
      std::shuffle(all.begin(), all.end(), rng);
      std::vector<std::uint32_t> ids(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n));
      auto expected = ids;
      std::sort(expected.begin(), expected.end());
      sortUniqueIds(ids, universe);
      EXPECT_EQ(ids, expected) << n << " ids of " << universe;
    }
  }
  core::ScopedPointFlags flags(1'000'000);
  for (std::uint32_t i = 0; i < 1'000'000; i += 997) ASSERT_FALSE(flags->test(i)) << i;
}

TEST(Combine, ReplaceAddSubtractIntersect) {
  const std::vector<std::uint32_t> current{1, 3, 5, 7}, result{3, 4, 5, 9};
  EXPECT_EQ(combine(current, result, CombineMode::Replace), result);
  EXPECT_EQ(combine(current, result, CombineMode::Add), (std::vector<std::uint32_t>{1, 3, 4, 5, 7, 9}));
  EXPECT_EQ(combine(current, result, CombineMode::Subtract), (std::vector<std::uint32_t>{1, 7}));
  EXPECT_EQ(combine(current, result, CombineMode::Intersect), (std::vector<std::uint32_t>{3, 5}));
  EXPECT_TRUE(combine({}, result, CombineMode::Intersect).empty());
}

}  // namespace
}  // namespace pcan::selection

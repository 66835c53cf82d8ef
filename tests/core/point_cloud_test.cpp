#include "core/point_cloud.h"

#include <gtest/gtest.h>

#include <limits>

namespace pcan::core {
namespace {

PointCloud threePoints() {
  PointCloud c;
  c.positions = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  c.colours = {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  c.extraFields.push_back({"psz", ScalarType::Float32, {0.5, 1.5, 2.5}});
  return c;
}

TEST(PointCloud, GlobalPositionAddsOriginInDouble) {
  PointCloud c;
  c.origin = {636896.0, 849087.0, 430.0};
  c.positions = {{0.33f, 0.70f, 0.125f}};
  const auto g = c.globalPosition(0);
  EXPECT_NEAR(g.x(), 636896.33, 1e-6);
  EXPECT_NEAR(g.y(), 849087.70, 1e-6);
  EXPECT_DOUBLE_EQ(g.z(), 430.125);
}

TEST(PointCloud, ResizeKeepsAbsentAttributesAbsent) {
  PointCloud c = threePoints();
  c.resize(5);
  EXPECT_EQ(c.pointCount(), 5u);
  EXPECT_EQ(c.colours.size(), 5u);
  EXPECT_FALSE(c.hasNormals());
  EXPECT_EQ(c.extraFields[0].values.size(), 5u);
}

TEST(PointCloud, RemovePointsCompactsEveryArrayInOrder) {
  PointCloud c = threePoints();
  EXPECT_EQ(c.removePoints({0, 1, 0}), 1u);
  ASSERT_EQ(c.pointCount(), 2u);
  EXPECT_EQ(c.positions[1], (Vec3f{7, 8, 9}));
  EXPECT_EQ(c.colours[1], (Rgb8{3, 3, 3}));
  EXPECT_EQ(c.extraFields[0].values[1], 2.5);
}

TEST(PointCloud, ValidateRejectsAttributeOfWrongSize) {
  PointCloud c = threePoints();
  c.colours.pop_back();
  const auto s = c.validate();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::CountMismatch);
}

TEST(PointCloud, ValidateRejectsNonFinitePosition) {
  PointCloud c = threePoints();
  c.positions[2].y = std::numeric_limits<float>::quiet_NaN();
  const auto s = c.validate();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "point 2 is not finite");
}

TEST(PointCloud, LocalBoundsCoverAllPoints) {
  const auto [lo, hi] = threePoints().localBounds();
  EXPECT_EQ(lo, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(hi, Eigen::Vector3f(7, 8, 9));
}

TEST(Error, DescribeUsesLineOrByteGrammar) {
  EXPECT_EQ(makeLineError(ErrorCode::Malformed, "bad", "a.ply", 7).describe(), "a.ply:7: bad");
  EXPECT_EQ(makeByteError(ErrorCode::Truncated, "short", "a.pcf", 48).describe(), "a.pcf@byte 48: short");
  EXPECT_EQ(makeError(ErrorCode::IoFailure, "gone", "a.ptx").describe(), "a.ptx: gone");
}

}  // namespace
}  // namespace pcan::core

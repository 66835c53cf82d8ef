#include "io/ply/ply_writer.h"

#include <gtest/gtest.h>

#include "io/ply/ply_reader.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

void expectSameCloud(const core::PointCloud& a, const core::PointCloud& b) {
  ASSERT_EQ(a.pointCount(), b.pointCount());
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_TRUE(a.positions == b.positions);
  EXPECT_TRUE(a.normals == b.normals);
  EXPECT_TRUE(a.colours == b.colours);
  EXPECT_TRUE(a.alpha == b.alpha);
  EXPECT_TRUE(a.intensity == b.intensity);
  EXPECT_TRUE(a.curvature == b.curvature);
  ASSERT_EQ(a.extraFields.size(), b.extraFields.size());
  for (std::size_t k = 0; k < a.extraFields.size(); ++k) {
    EXPECT_EQ(a.extraFields[k].name, b.extraFields[k].name);
    EXPECT_EQ(a.extraFields[k].sourceType, b.extraFields[k].sourceType);
    EXPECT_TRUE(a.extraFields[k].values == b.extraFields[k].values) << a.extraFields[k].name;
  }
}

class PlyRoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(PlyRoundTrip, KeepsEveryValueExactly) {
  test::TempDir dir;
  auto cloud = test::makeRandomCloud(20000, 42);  // seed 42
  cloud.alpha.assign(cloud.pointCount(), 200);
  cloud.curvature.assign(cloud.pointCount(), 0.125f);
  cloud.extraFields.push_back({"label", core::ScalarType::UInt32, {}});
  cloud.extraFields.back().values.resize(cloud.pointCount());
  for (std::size_t i = 0; i < cloud.pointCount(); ++i)
    cloud.extraFields.back().values[i] = static_cast<double>(i * 7919);
  PlyWriteOptions options;
  options.ascii = GetParam();
  const auto path = dir.path("cloud.ply");
  ASSERT_TRUE(writePly(path, cloud, options).ok());
  auto back = readPly(path);
  ASSERT_TRUE(back.ok()) << back.error().describe();
  expectSameCloud(cloud, back.value().cloud);
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyRoundTrip, ::testing::Values(false, true),
                         [](const auto& testInfo) { return testInfo.param ? "Ascii" : "BinaryLittleEndian"; });

TEST(PlyWriter, RestoresGeoreferencedCoordinatesAsDoubles) {
  test::TempDir dir;
  core::PointCloud cloud;
  cloud.origin = {636896.0, 849087.0, 430.0};
  cloud.positions = {{0.33f, 0.70f, 1.0f}, {-12.5f, 3.25f, 0.0f}};
  for (bool ascii : {false, true}) {
    const auto path = dir.path(ascii ? "geo_ascii.ply" : "geo.ply");
    PlyWriteOptions options;
    options.ascii = ascii;
    ASSERT_TRUE(writePly(path, cloud, options).ok());
    EXPECT_NE(test::readBytes(path).find("property double x"), std::string::npos);
    auto back = readPly(path);
    ASSERT_TRUE(back.ok());
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR((back.value().cloud.globalPosition(i) - cloud.globalPosition(i)).norm(), 0.0, 1e-9);
    }
  }
}

TEST(PlyWriter, ReadsBackWhatTheRealFileHeld) {
  PCAN_REQUIRE_SHARED_DATA();
  // A file written by another program (assimp's pond: normals, diffuse_* colours, psz) survives
  // being rewritten by us.
  test::TempDir dir;
  auto original = readPly(test::sharedData("ply/assimp-pond-binary-le-points-normals-colors.ply"));
  ASSERT_TRUE(original.ok());
  ASSERT_TRUE(writePly(dir.path("pond.ply"), original.value().cloud).ok());
  auto back = readPly(dir.path("pond.ply"));
  ASSERT_TRUE(back.ok());
  expectSameCloud(original.value().cloud, back.value().cloud);
}

}  // namespace
}  // namespace pcan::io

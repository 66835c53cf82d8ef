// Every PLY, PTX, PCD, PTS, XYZ and LAS file in ../shared/data (written by other programs, see its PROVENANCE.md)
// loads with the counts PROVENANCE.md states; first values are checked against the file's own
// bytes or text, decoded here independently of the reader.
#include <gtest/gtest.h>

#include <cstring>

#include "document/dataset_loading.h"
#include "io/dataset_io.h"
#include "io/ply/ply_reader.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

using document::loadDataset;
using document::LoadOptions;
using document::NormalsOnLoad;

struct RealFile {
  const char* path;
  std::size_t points;
  std::size_t maps;
  const char* properties;  // space separated, as summarised by pcannotate info
};

class RealDataLoads : public ::testing::TestWithParam<RealFile> {};

LoadOptions asInTheFile() {
  LoadOptions o;
  o.normals = NormalsOnLoad::Skip;
  return o;
}

TEST_P(RealDataLoads, WithStatedCounts) {
  PCAN_REQUIRE_SHARED_DATA();
  auto d = loadDataset({test::sharedData(GetParam().path)}, asInTheFile());
  ASSERT_TRUE(d.ok()) << d.error().describe();
  EXPECT_EQ(d.value().cloud.pointCount(), GetParam().points);
  EXPECT_EQ(d.value().maps.size(), GetParam().maps);
  EXPECT_TRUE(d.value().validate().ok());
  std::string props = "x y z";
  const auto& c = d.value().cloud;
  if (c.hasNormals()) props += " nx ny nz";
  if (c.hasColours()) props += " red green blue";
  if (c.hasAlpha()) props += " alpha";
  if (c.hasIntensity()) props += " intensity";
  if (c.hasScanGrid()) props += " scan row col";
  for (const auto& f : c.extraFields) props += " " + f.name;
  EXPECT_EQ(props, GetParam().properties);
}

// By default every cloud comes with normals: its own when the file has them, else estimated ones.
TEST_P(RealDataLoads, WithNormalsByDefault) {
  PCAN_REQUIRE_SHARED_DATA();
  auto plain = loadDataset({test::sharedData(GetParam().path)}, asInTheFile());
  auto d = loadDataset({test::sharedData(GetParam().path)});
  ASSERT_TRUE(d.ok() && plain.ok());
  const auto& c = d.value().cloud;
  if (c.pointCount() == 0) return;
  ASSERT_TRUE(c.hasNormals());
  EXPECT_TRUE(d.value().validate().ok());
  if (plain.value().cloud.hasNormals()) {
    EXPECT_TRUE(c.normals == plain.value().cloud.normals);  // as written, even when not unit length
    // The document's IndexCache estimates it when a tool needs it, unless the file has its own.
    EXPECT_EQ(c.hasCurvature(), plain.value().cloud.hasCurvature());
  } else {
    for (const auto& n : c.normals) ASSERT_NEAR(n.x * n.x + n.y * n.y + n.z * n.z, 1.0f, 1e-4f);
    EXPECT_TRUE(c.hasCurvature());
    EXPECT_NE(d.value().notes.back().find("estimated normals: "), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealDataLoads,
    ::testing::Values(
        RealFile{"ply/happly-platonic-shelf-binary-big-endian-double.ply", 50, 0, "x y z"},
        RealFile{"ply/assimp-pond-binary-le-points-normals-colors.ply", 70051, 0, "x y z nx ny nz red green blue psz"},
        RealFile{"ply/open3d-frag115-binary-le-mesh-normals-rgb.ply", 64365, 0, "x y z nx ny nz red green blue"},
        RealFile{"ply/trimesh-ascii-custom-element-lists.ply", 5, 0, "x y z"},
        RealFile{"ply/trimesh-binary-zero-vertices.ply", 0, 0, "x y z"},
        RealFile{"ply/trimesh-fuze-binary-rgba-face-texcoord-colors.ply", 502, 0, "x y z red green blue alpha"},
        RealFile{"ply/pdal-ascii-trailing-whitespace.ply", 3, 0, "x y z"},
        RealFile{"ply/pdal-binary-cloudcompare-obj-info.ply", 3, 0, "x y z"},
        RealFile{"ply/pdal-ascii-vcg-extra-props-char-color.ply", 1, 0, "x y z nx ny nz red green blue alpha omg"},
        RealFile{"ply/tinyply-icosahedron-ascii-normals-faces.ply", 12, 0, "x y z nx ny nz"},
        RealFile{"ply/assimp-ascii-points-rgb-then-normals.ply", 4, 0, "x y z nx ny nz red green blue"},
        RealFile{"ptx/pdal-autzen-15x71-rgb.ptx", 1065, 1, "x y z red green blue intensity scan row col"},
        RealFile{"ptx/pdal-complex-transform-invalid-points.ptx", 4, 1, "x y z red green blue intensity scan row col"},
        RealFile{"ptx/pdal-two-scans-scaled-transform-no-final-eol.ptx", 8, 2, "x y z intensity scan row col"},
        RealFile{"pcd/pcl-bunny-ascii-v0.5.pcd", 397, 0, "x y z"},
        RealFile{"pcd/pcl-colored-cloud-binary-rgb-normals.pcd", 1000, 0, "x y z nx ny nz red green blue"},
        RealFile{"pcd/open3d-fragment-binary-rgb-normals.pcd", 113662, 0, "x y z nx ny nz red green blue"},
        RealFile{"pcd/pcl-table-scene-mug-organized-binary-compressed.pcd", 209280, 1,
                 "x y z red green blue alpha scan row col"},
        RealFile{"pcd/pdal-autzen-binary-mixed-types.pcd", 1065, 0,
                 "x y z red green blue intensity ReturnNumber NumberOfReturns ScanDirectionFlag EdgeOfFlightLine "
                 "Classification ScanAngleRank UserData PointSourceId GpsTime"},
        RealFile{"pts/pdal-tls-xyz-intensity-rgb.pts", 19, 0, "x y z red green blue intensity"},
        RealFile{"pts/pdal-xyz-intensity-only.pts", 8, 0, "x y z intensity"},
        RealFile{"xyz/trimesh-agisoft-xyzrgb-int.xyz", 100, 0, "x y z red green blue"},
        RealFile{"xyz/trimesh-cloudcompare-xyzrgba-float.xyz", 101, 0, "x y z red green blue alpha"},
        // Record fields zero in every point are not kept (UserData, ScanChannel here; all of them in laspy's).
        RealFile{"las/pdal-1.4-pdrf6.las", 1000, 0,
                 "x y z intensity ReturnNumber NumberOfReturns ScanDirectionFlag EdgeOfFlightLine Classification "
                 "ClassFlags ScanAngleRank PointSourceId GpsTime"},
        RealFile{"las/laspy-1.4-pdrf7-rgb.las", 22600, 0, "x y z red green blue intensity"}),
    [](const auto& testInfo) { return test::safeTestName(testInfo.param.path); });

TEST(RealData, SizedTypeNamesAreUnderstoodButTheFileHasNoZ) {
  PCAN_REQUIRE_SHARED_DATA();
  // PDAL's sized_dims.ply declares int8 x, uint16 y, int32 j, float64 i: every sized spelling is
  // accepted, and the file is refused only because x/y/z are required.
  const auto path = test::sharedData("ply/pdal-ascii-sized-type-names.ply");
  auto r = readPly(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().describe(), path + ":4: element 'vertex' has no scalar property 'z' (it has: x, y, j, i)");
}

template <typename T>
T littleEndianAt(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

TEST(RealData, BinaryValuesMatchTheFileBytes) {
  PCAN_REQUIRE_SHARED_DATA();
  // open3d frag_115: float xyz nx ny nz, uchar rgb; 27-byte rows right after the header.
  const auto path = test::sharedData("ply/open3d-frag115-binary-le-mesh-normals-rgb.ply");
  const std::string bytes = test::readBytes(path);
  const std::size_t body = bytes.find("end_header\n") + 11;
  auto d = readPly(path);
  ASSERT_TRUE(d.ok());
  const auto& c = d.value().cloud;
  for (std::size_t i : {std::size_t{0}, std::size_t{1}, std::size_t{64364}}) {
    const std::size_t row = body + i * 27;
    EXPECT_EQ(c.positions[i].x, littleEndianAt<float>(bytes, row));
    EXPECT_EQ(c.positions[i].z, littleEndianAt<float>(bytes, row + 8));
    EXPECT_EQ(c.normals[i].y, littleEndianAt<float>(bytes, row + 16));
    EXPECT_EQ(c.colours[i].b, littleEndianAt<std::uint8_t>(bytes, row + 26));
  }
}

TEST(RealData, BigEndianDoublesMatchTheFileBytes) {
  PCAN_REQUIRE_SHARED_DATA();
  const auto path = test::sharedData("ply/happly-platonic-shelf-binary-big-endian-double.ply");
  const std::string bytes = test::readBytes(path);
  const std::size_t body = bytes.find("end_header\n") + 11;
  auto d = readPly(path);
  ASSERT_TRUE(d.ok());
  for (std::size_t i = 0; i < 50; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      std::uint64_t bits = littleEndianAt<std::uint64_t>(bytes, body + i * 24 + static_cast<std::size_t>(axis) * 8);
      bits = __builtin_bswap64(bits);
      double expected;
      std::memcpy(&expected, &bits, 8);
      EXPECT_NEAR(d.value().cloud.globalPosition(i)[axis], expected, 1e-6) << i;
    }
  }
}

TEST(RealData, AsciiValuesMatchTheText) {
  PCAN_REQUIRE_SHARED_DATA();
  auto d = readPly(test::sharedData("ply/pdal-ascii-vcg-extra-props-char-color.ply"));
  ASSERT_TRUE(d.ok());
  const auto& c = d.value().cloud;
  // "-2.64944 -13.0955 0.00640115 -0.0237552 -0.00902114 0.999665 63 200 64 255 1234"
  EXPECT_EQ(c.positions[0], (core::Vec3f{-2.64944f, -13.0955f, 0.00640115f}));
  EXPECT_EQ(c.normals[0], (core::Vec3f{-0.0237552f, -0.00902114f, 0.999665f}));
  EXPECT_EQ(c.colours[0], (core::Rgb8{63, 200, 64}));
  EXPECT_EQ(c.alpha[0], 255);
  EXPECT_EQ(c.findExtraField("omg")->values[0], 1234);
  EXPECT_EQ(c.findExtraField("omg")->sourceType, core::ScalarType::Int32);

  auto p = readPly(test::sharedData("ply/assimp-ascii-points-rgb-then-normals.ply"));
  ASSERT_TRUE(p.ok());
  // Colours declared before normals: "0.0 1.0 0.0 255 255 0 1.0 0.0 0.0"
  EXPECT_EQ(p.value().cloud.colours[2], (core::Rgb8{255, 255, 0}));
  EXPECT_EQ(p.value().cloud.normals[2], (core::Vec3f{1, 0, 0}));
}

}  // namespace
}  // namespace pcan::io

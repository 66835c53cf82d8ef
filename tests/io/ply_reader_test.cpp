#include "io/ply/ply_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <mutex>

#include "io/ply/ply_writer.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

using test::testData;

core::Dataset load(const std::string& path, PlyReadOptions options = {}) {
  auto r = readPly(path, options);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
  return r.ok() ? std::move(r.value()) : core::Dataset{};
}

TEST(PlyReader, ReadsAsciiWithWindowsLineEnds) {
  const auto d = load(testData("valid/ply_ascii_crlf.ply"));
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_EQ(d.cloud.positions[1], (core::Vec3f{4, 5, 6}));
  EXPECT_EQ(d.sourceFormat, "ply ascii");
}

// Blender 2.4x writes its credit as a bare line in the header; a misspelt keyword stays an error.
TEST(PlyReader, ReadsAFreeTextHeaderLineWithANoteButNotAMisspeltKeyword) {
  const std::string body = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n";
  const std::string blender = "ply\nformat ascii 1.0\nCreated by Blender3D 249 - www.blender.org, source file: 'a.blend'\n" + body;
  auto d = readPlyBuffer(blender.data(), blender.size(), "b.ply");
  ASSERT_TRUE(d.ok()) << d.error().describe();
  EXPECT_EQ(d.value().cloud.pointCount(), 1u);
  ASSERT_FALSE(d.value().notes.empty());
  EXPECT_EQ(d.value().notes.front(), "header line 3 is free text without the 'comment' keyword: read as a comment");
  const std::string upper = "ply\nformat ascii 1.0\nComment made by hand\n" + body;
  d = readPlyBuffer(upper.data(), upper.size(), "c.ply");
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(d.value().notes.empty());
  const std::string typo = "ply\nformat ascii 1.0\nelemnt vertex 1\n" + body;
  d = readPlyBuffer(typo.data(), typo.size(), "t.ply");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().describe(), "t.ply:3: unknown header keyword 'elemnt' (a misspelt 'element'?)");
}

TEST(PlyReader, ScalesFloatColoursToBytes) {
  const auto d = load(testData("valid/ply_ascii_float_colours.ply"));
  ASSERT_TRUE(d.cloud.hasColours());
  EXPECT_EQ(d.cloud.colours[0], (core::Rgb8{255, 128, 0}));
  EXPECT_EQ(d.cloud.colours[1], (core::Rgb8{0, 64, 255}));
}

TEST(PlyReader, SkipsVertexListPropertyAndKeepsLaterValues) {
  const auto d = load(testData("valid/ply_ascii_vertex_list_property.ply"));
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_EQ(d.cloud.positions[0], (core::Vec3f{1, 2, 3}));
  EXPECT_EQ(d.cloud.positions[1], (core::Vec3f{4, 5, 6}));
  ASSERT_TRUE(d.cloud.hasIntensity());
  EXPECT_EQ(d.cloud.intensity[1], 65535.0f);
  EXPECT_NE(std::find(d.notes.begin(), d.notes.end(), "skipped vertex list property 'neighbours'"), d.notes.end());
}

TEST(PlyReader, ReadsEveryScalarTypeBigEndianInAnyOrder) {
  const auto d = load(testData("valid/ply_binary_be_all_types.ply"));
  const auto& c = d.cloud;
  ASSERT_EQ(c.pointCount(), 2u);
  EXPECT_EQ(d.sourceFormat, "ply binary_big_endian");
  // Double coordinates far from zero: an origin keeps them to well under a millimetre.
  EXPECT_NE(c.origin, Eigen::Vector3d::Zero());
  EXPECT_NEAR(c.globalPosition(0).x(), 1.5, 1e-6);
  EXPECT_NEAR(c.globalPosition(0).y(), 636896.33, 1e-4);
  EXPECT_NEAR(c.globalPosition(0).z(), 3.25, 1e-6);
  EXPECT_NEAR(c.globalPosition(1).y(), 636901.70, 1e-4);
  EXPECT_EQ(c.colours[0], (core::Rgb8{200, 10, 255}));  // blue is a signed char -1: its bits, 255
  EXPECT_EQ(c.colours[1], (core::Rgb8{0, 255, 127}));
  EXPECT_EQ(c.normals[0].x, 0.5f);
  auto field = [&](const char* name) { return c.findExtraField(name); };
  ASSERT_TRUE(field("c8") && field("s16") && field("u16") && field("s32") && field("u32"));
  EXPECT_EQ(field("c8")->values[0], -5);
  EXPECT_EQ(field("s16")->values[0], -30000);
  EXPECT_EQ(field("u16")->values[0], 60000);
  EXPECT_EQ(field("s32")->values[0], -2000000000);
  EXPECT_EQ(field("u32")->values[0], 4000000000.0);
  EXPECT_EQ(field("s32")->values[1], 2147483647);
  EXPECT_EQ(field("u32")->sourceType, core::ScalarType::UInt32);
}

TEST(PlyReader, SkipsListElementsBeforeAndAfterVertices) {
  const auto d = load(testData("valid/ply_binary_faces_before_vertices.ply"));
  ASSERT_EQ(d.cloud.pointCount(), 3u);
  EXPECT_EQ(d.cloud.positions[1], (core::Vec3f{1, 0, 0}));
  EXPECT_EQ(d.cloud.positions[2], (core::Vec3f{0, 1, 0}));
  EXPECT_NE(std::find(d.notes.begin(), d.notes.end(), "skipped element 'face' (2 rows)"), d.notes.end());
  EXPECT_NE(std::find(d.notes.begin(), d.notes.end(), "skipped element 'edge' (1 rows)"), d.notes.end());
}

TEST(PlyReader, DropsNonFinitePointsWhenAsked) {
  PlyReadOptions options;
  options.dropNonFinite = true;
  const auto d = load(testData("invalid/ply_nan_coordinate_ascii.ply"), options);
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_EQ(d.cloud.positions[1], (core::Vec3f{7, 8, 9}));
  EXPECT_EQ(d.notes.back(), "dropped 1 points with non-finite coordinates");
}

// ---- every defect gets its own message, naming file and line or byte -----------------------------

struct BadFile {
  const char* file;
  const char* message;  // what follows "<path>"
};

class PlyReaderRejects : public ::testing::TestWithParam<BadFile> {};

TEST_P(PlyReaderRejects, WithPositionedMessage) {
  const std::string path = testData(std::string("invalid/") + GetParam().file);
  auto r = readPly(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().describe(), path + GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    InvalidFiles, PlyReaderRejects,
    ::testing::Values(
        BadFile{"ply_truncated_binary.ply",
                "@byte 116: element 'vertex' declares 10 rows of 12 bytes (120) but only 60 bytes remain"},
        BadFile{"ply_truncated_ascii.ply", ":10: element 'vertex' declares 4 lines but the file ends after 2"},
        BadFile{"ply_extra_lines_ascii.ply",
                ":9: the header declares 1 body lines but the file holds 2; this line is the first one too many"},
        BadFile{"ply_trailing_bytes_binary.ply", "@byte 127: 4 bytes follow the last element the header declares"},
        BadFile{"ply_count_not_a_number.ply", ":3: element 'vertex' count 'abc' is not a number"},
        BadFile{"ply_unknown_type.ply",
                ":4: unknown type 'float128'; expected one of char uchar short ushort int uint float double (or int8 "
                "... float64)"},
        BadFile{
            "ply_unknown_encoding.ply",
            ":2: unknown encoding 'binary_middle_endian'; expected ascii, binary_little_endian or binary_big_endian"},
        BadFile{"ply_not_ply.ply", ":1: expected 'ply' as the first line, found 'PLY?'"},
        BadFile{"ply_no_end_header.ply", ":5: file ends before 'end_header'"},
        BadFile{"ply_non_numeric_ascii.ply", ":9: property 'y' value 'five' is not a valid float"},
        BadFile{"ply_too_few_values_ascii.ply", ":9: vertex line has 2 values, expected 3"},
        BadFile{"ply_nan_coordinate_ascii.ply",
                ":9: vertex 1 has a non-finite or out-of-range coordinate (use --drop-invalid to drop such points)"},
        BadFile{"ply_inf_coordinate_binary.ply",
                "@byte 127: vertex 1 has a non-finite coordinate (use --drop-invalid to drop such points)"},
        BadFile{"ply_missing_z.ply", ":3: element 'vertex' has no scalar property 'z' (it has: x, y)"},
        BadFile{"ply_absurd_vertex_count.ply",
                ":3: element 'vertex' count 99999999999999 exceeds the 2147483647 points a dataset can hold"},
        BadFile{"ply_lying_vertex_count.ply",
                "@byte 124: element 'vertex' declares 1000000000 rows of 12 bytes (12000000000) but only 12 bytes "
                "remain"},
        BadFile{"ply_list_overruns_file.ply", "@byte 190: file ends inside row 0 of element 'face' (declared 1 rows)"},
        BadFile{"ply_uchar_out_of_range_ascii.ply", ":9: property 'red' value '300' is not a valid uchar"}),
    [](const auto& testInfo) { return test::safeTestName(testInfo.param.file); });

TEST(PlyReader, MissingFileNamesThePath) {
  auto r = readPly("/nonexistent/room.ply");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().describe(), "/nonexistent/room.ply: cannot open: No such file or directory");
}

// A binary file cut at any byte must give an error, never a crash or invented values.
class PlyReaderBinaryPrefixes : public ::testing::TestWithParam<const char*> {};

TEST_P(PlyReaderBinaryPrefixes, AreAllRejected) {
  const std::string bytes = test::readBytes(testData(std::string("valid/") + GetParam()));
  ASSERT_TRUE(readPlyBuffer(bytes.data(), bytes.size(), "full").ok());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_FALSE(readPlyBuffer(bytes.data(), n, "prefix").ok()) << "prefix of " << n << " bytes";
  }
}

INSTANTIATE_TEST_SUITE_P(ValidFiles, PlyReaderBinaryPrefixes,
                         ::testing::Values("ply_binary_faces_before_vertices.ply",
                                           "ply_binary_vertex_list_property.ply", "ply_binary_be_all_types.ply"),
                         [](const auto& testInfo) { return test::safeTestName(testInfo.param); });

}  // namespace
}  // namespace pcan::io

namespace pcan::io {
namespace {

TEST(PlyReader, ReadIntoReusedDatasetLeavesNothingOfThePreviousFile) {
  PCAN_REQUIRE_SHARED_DATA();
  core::Dataset reused;
  ASSERT_TRUE(readPlyInto(test::sharedData("ply/assimp-pond-binary-le-points-normals-colors.ply"), reused).ok());
  ASSERT_TRUE(reused.cloud.hasNormals());
  const auto path = test::testData("valid/ply_ascii_crlf.ply");
  ASSERT_TRUE(readPlyInto(path, reused).ok());
  auto fresh = readPly(path);
  ASSERT_TRUE(fresh.ok());
  EXPECT_EQ(reused.cloud.pointCount(), 2u);
  EXPECT_FALSE(reused.cloud.hasNormals());
  EXPECT_FALSE(reused.cloud.hasColours());
  EXPECT_TRUE(reused.cloud.extraFields.empty());
  EXPECT_TRUE(reused.cloud.positions == fresh.value().cloud.positions);
  EXPECT_EQ(reused.notes, fresh.value().notes);
  EXPECT_FALSE(readPlyInto(test::testData("invalid/ply_truncated_binary.ply"), reused).ok());
  EXPECT_EQ(reused.cloud.pointCount(), 0u);
}

}  // namespace
}  // namespace pcan::io

namespace pcan::io {
namespace {

TEST(PlyReader, ReadsBinaryVerticesWhoseRowsHoldLists) {
  const auto d = load(testData("valid/ply_binary_vertex_list_property.ply"));
  const auto& c = d.cloud;
  ASSERT_EQ(c.pointCount(), 3u);
  EXPECT_NE(c.origin, Eigen::Vector3d::Zero());  // double z
  EXPECT_EQ(c.globalPosition(0), Eigen::Vector3d(1, 2, 5000.25));
  EXPECT_EQ(c.globalPosition(1), Eigen::Vector3d(3, 4, 5001.5));
  EXPECT_EQ(c.globalPosition(2), Eigen::Vector3d(5, 6, 5002.75));
  EXPECT_EQ(c.colours[2].r, 30);
  EXPECT_NE(std::find(d.notes.begin(), d.notes.end(), "skipped vertex list property 'neighbours'"), d.notes.end());
}

}  // namespace
}  // namespace pcan::io

namespace pcan::io {
namespace {

// A sink that records progress and asks to cancel once a fraction is reached.
class CancellingSink final : public core::ProgressSink {
 public:
  explicit CancellingSink(double cancelAt) : m_cancelAt(cancelAt) {}
  void report(double fraction, std::string_view) override {
    std::lock_guard lock(m_mutex);
    m_last = std::max(m_last, fraction);
    ++m_reports;
  }
  bool isCancelRequested() const override {
    std::lock_guard lock(m_mutex);
    return m_last >= m_cancelAt;
  }
  int reports() const { return m_reports; }
  double last() const { return m_last; }

 private:
  mutable std::mutex m_mutex;
  double m_cancelAt;
  double m_last = 0;
  int m_reports = 0;
};

std::string writeBigCloud(const test::TempDir& dir, bool ascii) {
  PlyWriteOptions options;
  options.ascii = ascii;
  const auto path = dir.path(ascii ? "big_ascii.ply" : "big.ply");
  EXPECT_TRUE(writePly(path, test::makeRandomCloud(600000, 11), options).ok());
  return path;
}

TEST(PlyReader, ReportsProgressUpToTheEnd) {
  test::TempDir dir;
  for (bool ascii : {false, true}) {
    CancellingSink sink(2.0);  // never cancels
    PlyReadOptions options;
    options.progress = &sink;
    auto d = readPly(writeBigCloud(dir, ascii), options);
    ASSERT_TRUE(d.ok());
    EXPECT_GT(sink.reports(), 1);
    EXPECT_GT(sink.last(), 0.9);
    EXPECT_LE(sink.last(), 1.0);
  }
}

TEST(PlyReader, CancelReturnsCancelledAndKeepsNothing) {
  test::TempDir dir;
  for (bool ascii : {false, true}) {
    CancellingSink sink(0.1);
    PlyReadOptions options;
    options.progress = &sink;
    const auto path = writeBigCloud(dir, ascii);
    auto d = readPly(path, options);
    ASSERT_FALSE(d.ok());
    EXPECT_EQ(d.error().code, core::ErrorCode::Cancelled);
    core::Dataset reused;
    EXPECT_EQ(readPlyInto(path, reused, options).error().code, core::ErrorCode::Cancelled);
    EXPECT_EQ(reused.cloud.pointCount(), 0u);
  }
}

}  // namespace
}  // namespace pcan::io

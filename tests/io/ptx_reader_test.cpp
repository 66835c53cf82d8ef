#include "io/ptx/ptx_reader.h"

#include <gtest/gtest.h>

#include <cctype>

#include "support/test_support.h"

namespace pcan::io {
namespace {

using test::sharedData;
using test::testData;

core::Dataset load(const std::vector<std::string>& paths, PtxReadOptions options = {}) {
  auto r = readPtx(paths, options);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
  return r.ok() ? std::move(r.value()) : core::Dataset{};
}

Eigen::Vector3d at(const core::Dataset& d, std::size_t i) {
  return d.cloud.globalPosition(i);
}

TEST(PtxReader, MapsColumnMajorLinesToRowMajorPixels) {
  // 2 columns x 2 rows; line k is column k / 2, row k % 2; line 1 is invalid.
  const auto d = load({testData("valid/ptx_xyz_only.ptx")});
  ASSERT_EQ(d.maps.size(), 1u);
  const auto& m = d.maps[0];
  EXPECT_EQ(m.cols, 2u);
  EXPECT_EQ(m.rows, 2u);
  ASSERT_EQ(d.cloud.pointCount(), 3u);
  EXPECT_EQ(m.pointIndex, (core::Array<std::int32_t>{0, 1, core::kInvalidPoint, 2}));
  EXPECT_EQ(at(d, 1), Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(d.cloud.row[2], 1u);
  EXPECT_EQ(d.cloud.col[2], 1u);
  EXPECT_FALSE(d.cloud.hasColours());
  EXPECT_FALSE(d.cloud.hasIntensity());
  EXPECT_FALSE(m.hasColour);
}

TEST(PtxReader, ReadsRgbWithoutIntensity) {
  const auto d = load({testData("valid/ptx_xyz_rgb_no_intensity.ptx")});
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_EQ(d.cloud.colours[1], (core::Rgb8{40, 50, 60}));
  EXPECT_FALSE(d.cloud.hasIntensity());
  EXPECT_EQ(d.maps[0].pointIndex[1], core::kInvalidPoint);
}

TEST(PtxReader, KeepsIntegerIntensityAsWritten) {
  const auto d = load({testData("valid/ptx_integer_intensity.ptx")});
  ASSERT_EQ(d.cloud.pointCount(), 3u);
  EXPECT_EQ(d.cloud.intensity[0], -2048.0f);
  EXPECT_EQ(d.cloud.intensity[2], 2047.0f);
}

TEST(PtxReader, AcceptsCrlfAndShortInvalidLines) {
  const auto d = load({testData("valid/ptx_crlf_short_invalid_lines.ptx")});
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_EQ(d.cloud.colours[1], (core::Rgb8{4, 5, 6}));
  EXPECT_EQ(d.cloud.intensity[1], 0.25f);
  EXPECT_EQ(d.maps[0].validPixelCount(), 2u);
}

TEST(PtxReader, RegistersEachScanOfSeveralSizesByItsMatrix) {
  const auto d = load({testData("valid/ptx_two_scans_two_sizes.ptx")});
  ASSERT_EQ(d.maps.size(), 2u);
  EXPECT_EQ(d.maps[1].cols, 3u);
  EXPECT_EQ(d.maps[1].rows, 1u);
  ASSERT_EQ(d.cloud.pointCount(), 4u);
  // Scan 1 rotates local x onto global y and shifts by (5, 6, 7).
  EXPECT_NEAR((at(d, 2) - Eigen::Vector3d(5, 7, 7)).norm(), 0, 1e-6);
  EXPECT_NEAR((at(d, 3) - Eigen::Vector3d(5, 6, 8)).norm(), 0, 1e-6);
  EXPECT_EQ(d.cloud.scanIndex[3], 1u);
  EXPECT_EQ(d.maps[1].pointIndex, (core::Array<std::int32_t>{2, core::kInvalidPoint, 3}));
  EXPECT_EQ(d.maps[1].viewpoint, Eigen::Vector3d(5, 6, 7));
  EXPECT_EQ(d.maps[1].registration(0, 1), -1.0);
}

TEST(PtxReader, SeveralFilesMakeOneDataset) {
  const auto d = load({testData("valid/ptx_xyz_only.ptx"), testData("valid/ptx_two_scans_two_sizes.ptx")});
  ASSERT_EQ(d.maps.size(), 3u);
  EXPECT_EQ(d.cloud.pointCount(), 7u);
  EXPECT_EQ(d.maps[2].pointIndex[0], 5);
  EXPECT_EQ(d.cloud.scanIndex[5], 2u);
  EXPECT_TRUE(d.validate().ok());
}

// ---- real files written by other programs -----------------------------------------------------

TEST(PtxReader, RealScaledTransformMakesBothScansAgree) {
  PCAN_REQUIRE_SHARED_DATA();
  // PROVENANCE.md: once scan 1's matrix (x+600000, y+800000, 2z+400) is applied, its 4 points
  // equal the 4 points of scan 2, which has the identity.
  const auto d = load({sharedData("ptx/pdal-two-scans-scaled-transform-no-final-eol.ptx")});
  ASSERT_EQ(d.maps.size(), 2u);
  ASSERT_EQ(d.cloud.pointCount(), 8u);
  for (std::size_t k = 0; k < 4; ++k) {
    // Scan 1 is 2x2 (file order = ids 0..3); scan 2 is 4 columns x 1 row.
    EXPECT_NEAR((at(d, k) - at(d, 4 + k)).norm(), 0.0, 1e-3) << "point " << k;
  }
  EXPECT_NEAR(at(d, 4).x(), 637012.24, 1e-3);
  EXPECT_NEAR(at(d, 5).y(), 849087.70, 1e-3);
  EXPECT_EQ(d.cloud.intensity[5], 0.004395f);
}

TEST(PtxReader, RealComplexTransformWithInvalidPoints) {
  PCAN_REQUIRE_SHARED_DATA();
  const auto d = load({sharedData("ptx/pdal-complex-transform-invalid-points.ptx")});
  ASSERT_EQ(d.maps.size(), 1u);
  const auto& m = d.maps[0];
  EXPECT_EQ(m.cols, 2u);
  EXPECT_EQ(m.rows, 6u);
  ASSERT_EQ(d.cloud.pointCount(), 4u);
  EXPECT_EQ(m.validPixelCount(), 4u);
  // Lines 4..7 are valid: column 0 rows 4,5 and column 1 rows 0,1.
  EXPECT_EQ(m.pointIndex[4 * 2 + 0], 0);
  EXPECT_EQ(m.pointIndex[5 * 2 + 0], 1);
  EXPECT_EQ(m.pointIndex[0 * 2 + 1], 2);
  EXPECT_EQ(m.pointIndex[1 * 2 + 1], 3);
  // Independent registration: global = R^T-as-written applied by hand, then the translation.
  const double r[3][3] = {
      {0.999979, -0.003604, -0.005365}, {0.003613, 0.999992, 0.001630}, {0.005359, -0.001650, 0.999984}};
  const double local[3] = {-0.005630, 0.645218, -0.440506};
  Eigen::Vector3d expected(-3.028748, -3.819741, -1.384333);
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < 3; ++k) expected[axis] += r[k][axis] * local[k];  // file line k is column k
  }
  EXPECT_NEAR((at(d, 0) - expected).norm(), 0.0, 1e-6);
  EXPECT_EQ(d.cloud.colours[0], (core::Rgb8{33, 38, 24}));
  EXPECT_EQ(d.cloud.intensity[0], 0.494911f);
}

TEST(PtxReader, RealGeoreferencedFileKeepsMillimetres) {
  PCAN_REQUIRE_SHARED_DATA();
  const auto d = load({sharedData("ptx/pdal-autzen-15x71-rgb.ptx")});
  ASSERT_EQ(d.cloud.pointCount(), 1065u);
  EXPECT_EQ(d.maps[0].cols, 15u);
  EXPECT_EQ(d.maps[0].rows, 71u);
  EXPECT_NEAR((at(d, 0) - Eigen::Vector3d(637012.24, 849028.31, 431.66)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((at(d, 1) - Eigen::Vector3d(636896.33, 849087.70, 446.39)).norm(), 0.0, 1e-3);
  EXPECT_EQ(d.cloud.colours[1], (core::Rgb8{54, 66, 68}));
  EXPECT_EQ(d.cloud.row[1], 1u);
  EXPECT_EQ(d.cloud.col[71], 1u);
}

// ---- bad input ------------------------------------------------------------------------------

struct BadFile {
  const char* file;
  const char* message;
};

class PtxReaderRejects : public ::testing::TestWithParam<BadFile> {};

TEST_P(PtxReaderRejects, WithPositionedMessage) {
  const std::string path = testData(std::string("invalid/") + GetParam().file);
  auto r = readPtx({path});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().describe(), path + GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    InvalidFiles, PtxReaderRejects,
    ::testing::Values(
        BadFile{"ptx_fewer_points_than_grid.ptx",
                ":1: scan declares 3 columns x 3 rows = 9 points but only 5 lines follow (--partial reads those)"},
        BadFile{"ptx_non_numeric_point.ptx", ":12: expected a number, found 'x'"},
        BadFile{"ptx_matrix_row_short.ptx", ":9: expected 4 numbers (registration matrix row), found only 3"},
        BadFile{"ptx_nan_point.ptx",
                ":12: point has a non-finite coordinate (use --drop-invalid to make such points invalid pixels)"},
        BadFile{"ptx_zero_columns.ptx", ":1: scan size 0 columns x 5 rows is not plausible (each must be 1..1048576)"},
        BadFile{"ptx_inconsistent_values.ptx", ":12: point line has 4 values, expected 7 like the scan's first point"},
        BadFile{"ptx_columns_not_a_number.ptx", ":1: expected the number of columns, found 'two'"},
        BadFile{"ptx_header_cut_short.ptx", ":1: scan header needs 10 lines but only 4 remain"},
        BadFile{"ptx_huge_grid.ptx",
                ":1: scan declares 1000000 columns x 1000000 rows = 1000000000000 points but only 1 lines follow "
                "(--partial reads those)"},
        BadFile{"ptx_colour_out_of_range.ptx", ":11: colour value 300 is outside 0..255"},
        // Found by fuzz_ptx: 8 values overflowed the parser's 7-value buffer.
        BadFile{"ptx_eight_values_per_line.ptx", ":11: point line has 8 or more values; PTX points are x y z, x y z i, x y z r g b or x y z i r g b"},
        BadFile{"ptx_five_values_per_line.ptx", ":11: point line has 5 values; PTX points are x y z, x y z i, x y z r g b or x y z i r g b"},
        // Found by fuzz_ptx: a finite double whose float offset from the origin overflows.
        BadFile{"ptx_point_beyond_float_range.ptx",
                ":15: point lies too far from the origin to be stored (use --drop-invalid to make such points invalid "
                "pixels)"}),
    [](const auto& testInfo) { return test::safeTestName(testInfo.param.file); });

TEST(PtxReader, NonFinitePointBecomesInvalidPixelWhenAsked) {
  PtxReadOptions options;
  options.dropNonFinite = true;
  const auto d = load({testData("invalid/ptx_nan_point.ptx")}, options);
  EXPECT_EQ(d.cloud.pointCount(), 1u);
  EXPECT_EQ(d.maps[0].pointIndex[1], core::kInvalidPoint);
}

// As PotreeConverter reads a PTX cut short: the lines there, the rest of the grid invalid.
TEST(PtxReader, PartialReadsTheLinesAScanHolds) {
  PtxReadOptions options;
  options.partial = true;
  const auto d = load({testData("invalid/ptx_fewer_points_than_grid.ptx")}, options);
  ASSERT_EQ(d.maps.size(), 1u);
  EXPECT_EQ(d.maps[0].pixelCount(), 9u);
  for (std::size_t k = 5; k < 9; ++k) {  // line k is column k / 3, row k % 3
    EXPECT_EQ(d.maps[0].pointIndex[(k % 3) * 3 + k / 3], core::kInvalidPoint) << k;
  }
  EXPECT_EQ(d.cloud.pointCount(), 5u);
  EXPECT_TRUE(d.validate().ok());
  EXPECT_EQ(d.notes.front(), "scan 0 declares 9 points, the file holds 5: read with --partial, the rest invalid pixels");
  // A grid far beyond its lines stays refused.
  auto huge = readPtx({testData("invalid/ptx_huge_grid.ptx")}, options);
  EXPECT_FALSE(huge.ok());
}

TEST(PtxReader, EveryPrefixFailsCleanlyOrLoadsFewerScans) {
  const std::string bytes = test::readBytes(testData("valid/ptx_two_scans_two_sizes.ptx"));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    auto r = readPtxBuffer(bytes.data(), n, "prefix");
    if (r.ok()) {
      // A cut inside the last number of a line can still parse; never more than the whole file.
      EXPECT_LE(r.value().cloud.pointCount(), 4u);
      EXPECT_TRUE(r.value().validate().ok());
    }
  }
}

}  // namespace
}  // namespace pcan::io

namespace pcan::io {
namespace {

class StopAtOnce final : public core::ProgressSink {
 public:
  void report(double, std::string_view) override {}
  bool isCancelRequested() const override { return true; }
};

TEST(PtxReader, CancelReturnsCancelled) {
  // The bundled sample is large enough (14 400 lines) for several chunks.
  StopAtOnce sink;
  PtxReadOptions options;
  options.progress = &sink;
  auto r = readPtx({PCAN_SAMPLE_PTX}, options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, core::ErrorCode::Cancelled);
}

TEST(PtxReader, BundledSampleIsTwoRegisteredScans) {
  auto r = readPtx({PCAN_SAMPLE_PTX});
  ASSERT_TRUE(r.ok()) << r.error().describe();
  ASSERT_EQ(r.value().maps.size(), 2u);
  EXPECT_EQ(r.value().maps[0].rows, 60u);
  EXPECT_EQ(r.value().maps[0].cols, 120u);
  // Registered into one room frame: the bounds are the room's walls (6 x 5 x 2.6 m, 3 mm noise).
  const auto [lo, hi] = r.value().cloud.localBounds();
  const Eigen::Vector3d min = r.value().cloud.origin + lo.cast<double>();
  const Eigen::Vector3d max = r.value().cloud.origin + hi.cast<double>();
  EXPECT_NEAR(min.x(), -3.0, 0.02);
  EXPECT_NEAR(max.x(), 3.0, 0.02);
  EXPECT_NEAR(min.y(), -2.5, 0.02);
  EXPECT_NEAR(max.z(), 2.6, 0.02);
}

}  // namespace
}  // namespace pcan::io

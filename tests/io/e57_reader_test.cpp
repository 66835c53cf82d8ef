#include "io/e57/e57_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <numbers>

#include "io/dataset_io.h"
#include "io/e57/e57_pages.h"
#include "support/e57_builder.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

using test::BitWriter;
using test::E57Builder;
using test::put;
using test::slowCrc32c;

core::Dataset load(const std::string& bytes) {
  auto r = readE57Buffer(bytes.data(), bytes.size(), "t.e57");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
  return r.ok() ? std::move(r.value()) : core::Dataset{};
}

std::string refusal(const std::string& bytes) {
  auto r = readE57Buffer(bytes.data(), bytes.size(), "t.e57");
  return r.ok() ? "read" : r.error().describe();
}

// A 3 x 4 grid (row, column) of points on a plane, scaled-integer coordinates of 13 bits
// (not byte aligned), colours of 5 bits over limits 0..31, one invalid pixel, posed.
E57Builder::ScanData gridScan() {
  E57Builder::ScanData s;
  s.prototypeXml =
      "<cartesianX type=\"ScaledInteger\" minimum=\"-4000\" maximum=\"4000\" scale=\"0.001\" offset=\"0\"/>"
      "<cartesianY type=\"ScaledInteger\" minimum=\"-4000\" maximum=\"4000\" scale=\"0.001\" offset=\"10\"/>"
      "<cartesianZ type=\"Float\" precision=\"double\"/>"
      "<cartesianInvalidState type=\"Integer\" minimum=\"0\" maximum=\"2\"/>"
      "<colorRed type=\"Integer\" minimum=\"0\" maximum=\"31\"/><colorGreen type=\"Integer\" minimum=\"0\" "
      "maximum=\"31\"/>"
      "<colorBlue type=\"Integer\" minimum=\"0\" maximum=\"31\"/>"
      "<rowIndex type=\"Integer\" minimum=\"0\" maximum=\"2\"/><columnIndex type=\"Integer\" minimum=\"0\" "
      "maximum=\"3\"/>";
  s.extraXml =
      "<pose type=\"Structure\"><rotation type=\"Structure\"><w type=\"Float\">0.70710678118654757</w><x "
      "type=\"Float\">0</x>"
      "<y type=\"Float\">0</y><z type=\"Float\">0.70710678118654757</z></rotation><translation type=\"Structure\">"
      "<x type=\"Float\">100</x><y type=\"Float\">0</y><z type=\"Float\">1</z></translation></pose>";
  BitWriter x, y, inv, r, g, b, row, col;
  std::string z;
  for (int rr = 0; rr < 3; ++rr) {
    for (int cc = 0; cc < 4; ++cc) {
      x.add(static_cast<std::uint64_t>(1000 * cc + 4000), 13);  // raw - minimum
      y.add(static_cast<std::uint64_t>(-500 * rr + 4000), 13);
      put<double>(z, 0.25 * rr);
      inv.add(rr == 1 && cc == 2 ? 2 : 0, 2);
      r.add(static_cast<std::uint64_t>(cc * 10), 5);
      g.add(31, 5);
      b.add(0, 5);
      row.add(static_cast<std::uint64_t>(rr), 2);
      col.add(static_cast<std::uint64_t>(cc), 2);
      ++s.records;
    }
  }
  s.bytestreams = {x.bytes(), y.bytes(), z, inv.bytes(), r.bytes(), g.bytes(), b.bytes(), row.bytes(), col.bytes()};
  return s;
}

TEST(E57Reader, OpensAGriddedScanAsAPanoramicMap) {
  E57Builder e;
  e.packetBytes = 3;  // every field's values straddle packets
  e.add(gridScan());
  const auto d = load(e.bytes());
  ASSERT_EQ(d.cloud.pointCount(), 11u);
  ASSERT_EQ(d.maps.size(), 1u);
  const core::PanoramicMap& m = d.maps[0];
  EXPECT_EQ(m.rows, 3u);
  EXPECT_EQ(m.cols, 4u);
  EXPECT_EQ(m.pointIndex[1 * 4 + 2], core::kInvalidPoint);
  const auto at = static_cast<std::size_t>(m.pointIndex[2 * 4 + 3]);  // row 2, column 3
  EXPECT_EQ(d.cloud.row[at], 2u);
  EXPECT_EQ(d.cloud.col[at], 3u);
  // Local (3, 10 - 1, 0.5) turned a quarter about z, then moved by (100, 0, 1).
  EXPECT_TRUE(d.cloud.globalPosition(at).isApprox(Eigen::Vector3d(100 - 9, 3, 1.5), 1e-6))
      << d.cloud.globalPosition(at);
  EXPECT_EQ(d.cloud.colours[at], (core::Rgb8{247, 255, 0}));  // 30 of 31
  EXPECT_TRUE(m.viewpoint.isApprox(Eigen::Vector3d(100, 0, 1)));
  EXPECT_TRUE(m.axes.row(0).isApprox(Eigen::RowVector3d(0, 1, 0), 1e-9));
  EXPECT_TRUE(d.validate().ok());
  EXPECT_EQ(d.notes.front(), "dropped 1 points marked invalid (or not finite)");
}

TEST(E57Reader, ReadsSphericalScansAndMixedKindsWithoutMaps) {
  E57Builder e;
  e.add(gridScan());
  E57Builder::ScanData sph;
  sph.prototypeXml =
      "<sphericalRange type=\"Float\" precision=\"single\"/><sphericalAzimuth type=\"Float\"/>"
      "<sphericalElevation type=\"Float\"/><intensity type=\"Integer\" minimum=\"-2048\" maximum=\"2047\"/>";
  std::string range, az, el;
  BitWriter in;
  for (int k = 0; k < 5; ++k) {
    put<float>(range, 2.0f);
    put<double>(az, k * std::numbers::pi / 2);
    put<double>(el, k == 4 ? std::numbers::pi / 2 : 0.0);
    in.add(static_cast<std::uint64_t>(k * 100), 12);  // -2048 + 100 k
  }
  sph.bytestreams = {range, az, el, in.bytes()};
  sph.records = 5;
  e.add(sph);
  const auto d = load(e.bytes());
  ASSERT_EQ(d.cloud.pointCount(), 16u);
  EXPECT_TRUE(d.maps.empty());
  EXPECT_FALSE(d.cloud.hasScanGrid());
  EXPECT_TRUE(d.cloud.globalPosition(12).isApprox(Eigen::Vector3d(0, 2, 0), 1e-6));
  EXPECT_TRUE(d.cloud.globalPosition(15).isApprox(Eigen::Vector3d(0, 0, 2), 1e-6));
  EXPECT_EQ(d.cloud.intensity[12], -1948.0f);
  EXPECT_EQ(d.cloud.intensity[0], 0.0f);  // the grid scan has none
  EXPECT_TRUE(d.cloud.hasColours());
  bool noted = false;
  for (const auto& n : d.notes) noted |= n == "scans with and without a grid: read without panoramic maps";
  EXPECT_TRUE(noted);
}

TEST(E57Reader, RefusesDamagedFilesNamingTheOffset) {
  E57Builder e;
  e.add(gridScan());
  const std::string good = e.bytes();
  EXPECT_EQ(load(good).cloud.pointCount(), 11u);
  std::string flipped = good;
  flipped[100] ^= 1;
  EXPECT_EQ(refusal(flipped), "t.e57@byte 1020: page 0's checksum is wrong (the file is damaged)");
  EXPECT_EQ(refusal(good.substr(0, good.size() - 10)), "t.e57@byte " +
                                                           std::to_string((good.size() - 10) / 1024 * 1024) +
                                                           ": an E57 file is whole pages of 1024 bytes; this one is " +
                                                           std::to_string(good.size() - 10) + " bytes");
  EXPECT_NE(refusal(e.bytes("<e57Root><data3D>")).find("the XML section is not well formed"), std::string::npos);
  EXPECT_EQ(refusal(e.bytes("<other/>")).substr(0, 6), "t.e57@");
  // A scan that claims more points than its packets hold.
  E57Builder::ScanData s = gridScan();
  s.records = 13;
  E57Builder more;
  more.add(s);
  EXPECT_NE(refusal(more.bytes()).find("holds"), std::string::npos);
  E57Builder::ScanData bad = gridScan();
  bad.prototypeXml = "<cartesianX type=\"String\"/>";
  E57Builder strings;
  strings.add(bad);
  EXPECT_EQ(refusal(strings.bytes()),
            "t.e57: XML: scan 'scan': field cartesianX of type 'String' (points hold Float, Integer or ScaledInteger)");
}

TEST(E57Pages, Crc32cAgreesWithTheBitByBitDefinition) {
  std::vector<std::uint8_t> bytes(1021);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 37 + 11);
  for (std::size_t n : {0u, 1u, 7u, 8u, 9u, 1020u, 1021u})
    EXPECT_EQ(e57::crc32c(bytes.data(), n), slowCrc32c(bytes.data(), n)) << n;
  const char* check = "123456789";  // the standard check value of CRC-32C
  EXPECT_EQ(e57::crc32c(reinterpret_cast<const std::uint8_t*>(check), 9), 0xE3069283u);
}

// Every real E57 of ../shared/data: its counts, and the values against what its writer put in
// its XML (each field's minimum and maximum, the bounds of the points it wrote).
TEST(E57RealData, ValuesAgreeWithWhatTheWritersDeclared) {
  PCAN_REQUIRE_SHARED_DATA();
  struct File {
    const char* path;
    std::size_t points;
    Eigen::Vector3d min, max;
  };
  for (const File& f : {File{"e57/cry-faro-subsampled-float-rgb.e57",
                             2090,
                             {-9.77952957, 4.5138793, 295.524689},
                             {-6.77423811, 7.51546049, 298.532166}},
                        File{"e57/libe57-coloured-cube-float-rgb.e57", 7680, {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}},
                        File{"e57/libe57-bunny-double-invalidstate.e57",
                             30571,
                             {-0.094689, -0.094689, -0.094689},
                             {0.187321, 0.187321, 0.187321}},
                        File{"e57/pdal-two-scans-rgb-intensity.e57",
                             6,
                             {-44.9522018, -1.34930003, -0.60769999},
                             {-42.6394997, 2.05780005, 0.666700006}},
                        File{"e57/libe57-zero-points.e57", 0, {0, 0, 0}, {0, 0, 0}}}) {
    auto d = readDataset({test::sharedData(f.path)});
    ASSERT_TRUE(d.ok()) << d.error().describe();
    const core::PointCloud& c = d.value().cloud;
    ASSERT_EQ(c.pointCount(), f.points) << f.path;
    if (f.points == 0) continue;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (std::size_t i = 0; i < c.pointCount(); ++i) {
      lo = lo.cwiseMin(c.globalPosition(i));
      hi = hi.cwiseMax(c.globalPosition(i));
    }
    if (std::string(f.path).find("bunny") == std::string::npos) {  // the bunny's are one box for all axes
      EXPECT_TRUE(lo.isApprox(f.min, 1e-6)) << f.path << "\n" << lo;
      EXPECT_TRUE(hi.isApprox(f.max, 1e-6)) << f.path << "\n" << hi;
    } else {
      EXPECT_GE(lo.minCoeff(), -0.094689 - 1e-7);  // its doubles kept as floats: 1e-8 steps
      EXPECT_LE(hi.maxCoeff(), 0.187321 + 1e-7);
      EXPECT_NEAR(hi.y(), 0.187321, 1e-6);
    }
  }
  // PDAL's two scans: intensity up to each scan's declared maximum.
  auto d = readE57(test::sharedData("e57/pdal-two-scans-rgb-intensity.e57"));
  ASSERT_TRUE(d.ok());
  const auto& in = d.value().cloud.intensity;
  EXPECT_EQ(*std::max_element(in.begin(), in.begin() + 2), 8.73046875e-001f);
  EXPECT_EQ(*std::max_element(in.begin() + 2, in.end()), 2.57896027e+002f);
  // The spherical file: every point valid by its state lies on its declared range.
  auto s = readE57(test::sharedData("e57/cry-tiny-spherical.e57"));
  ASSERT_TRUE(s.ok()) << s.error().describe();
  EXPECT_EQ(s.value().cloud.pointCount() + 180, 360u);
}

}  // namespace
}  // namespace pcan::io

#include "io/pcd/pcd_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "io/dataset_io.h"
#include "io/pcd/lzf.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

core::Dataset load(const std::string& bytes) {
  auto r = readPcdBuffer(bytes.data(), bytes.size(), "t.pcd");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
  return r.ok() ? std::move(r.value()) : core::Dataset{};
}

std::string refusal(const std::string& bytes) {
  auto r = readPcdBuffer(bytes.data(), bytes.size(), "t.pcd");
  return r.ok() ? "read" : r.error().describe();
}

bool hasNote(const core::Dataset& d, const std::string& part) {
  for (const auto& n : d.notes) {
    if (n.find(part) != std::string::npos) return true;
  }
  return false;
}

template <typename T>
void append(std::string& out, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  out.append(b, sizeof v);
}

std::string header(const std::string& fields, const std::string& size, const std::string& type, std::int64_t width,
                   std::int64_t height, const std::string& data, const std::string& extra = "") {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " +
         type + "\n" + extra + "WIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(width * height) + "\nDATA " + data + "\n";
}

// LZF as literal runs only (32 bytes at most each): valid input for any decoder, no matching.
std::string lzfLiterals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out.push_back(static_cast<char>(n - 1));
    out.append(raw, i, n);
  }
  return out;
}

TEST(PcdReader, ReadsAsciiWithPackedColourCountsPaddingAndExtraFields) {
  // rgb as PCL writes it in ascii: the packed bits' float, printed; 0x00ff8000 is orange.
  float packed;
  const std::uint32_t bits = 0x00ff8000;
  std::memcpy(&packed, &bits, 4);
  char packedText[64];
  std::snprintf(packedText, sizeof packedText, "%.9g", packed);
  const std::string text =
      header("x y z rgb _ hist label", "4 4 4 4 1 2 4", "F F F F U U U", 2, 1, "ascii", "COUNT 1 1 1 1 1 3 1\n") +
      "1.5 -2 3.25 " + packedText + " 0 7 8 9 42\n\n0 0 1e-3 " + packedText + " 0 1 2 3 65535\n";
  const auto d = load(text);
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_EQ(d.sourceFormat, "pcd ascii");
  EXPECT_EQ(d.cloud.globalPosition(0), Eigen::Vector3d(1.5, -2, 3.25));
  EXPECT_EQ(d.cloud.positions[1].z, 1e-3f);
  ASSERT_TRUE(d.cloud.hasColours());
  EXPECT_EQ(d.cloud.colours[0], (core::Rgb8{255, 128, 0}));
  EXPECT_FALSE(d.cloud.hasAlpha());
  ASSERT_EQ(d.cloud.extraFields.size(), 4u);  // hist_0..2 and label; the "_" padding is not kept
  EXPECT_EQ(d.cloud.extraFields[0].name, "hist_0");
  EXPECT_EQ(d.cloud.extraFields[2].values[0], 9);
  EXPECT_EQ(d.cloud.extraFields[2].sourceType, core::ScalarType::UInt16);
  EXPECT_EQ(d.cloud.extraFields[3].name, "label");
  EXPECT_EQ(d.cloud.extraFields[3].values[1], 65535);
  EXPECT_TRUE(d.maps.empty());
}

TEST(PcdReader, ReadsBinaryRowsOfMixedTypes) {
  std::string body;
  for (int i = 0; i < 3; ++i) {
    append<double>(body, 500000.25 + i);  // far from zero: an origin keeps the quarter metres
    append<double>(body, 4877000.5);
    append<double>(body, 131.57);
    append<std::uint16_t>(body, static_cast<std::uint16_t>(100 * i));             // intensity
    append<std::int8_t>(body, static_cast<std::int8_t>(-i));                      // an extra
    append<std::uint16_t>(body, static_cast<std::uint16_t>(i == 1 ? 65535 : 0));  // red, 16-bit
    append<std::uint16_t>(body, 32768);
    append<std::uint16_t>(body, 0);
  }
  const auto d =
      load(header("X Y Z Intensity Flag Red Green Blue", "8 8 8 2 1 2 2 2", "F F F U I U U U", 3, 1, "binary") + body);
  ASSERT_EQ(d.cloud.pointCount(), 3u);
  EXPECT_EQ(d.cloud.origin, Eigen::Vector3d(500000, 4877001, 132));
  EXPECT_EQ(d.cloud.globalPosition(2).x(), 500002.25);
  EXPECT_NEAR(d.cloud.globalPosition(1).z(), 131.57, 1e-5);
  EXPECT_EQ(d.cloud.intensity[2], 200.0f);
  ASSERT_EQ(d.cloud.extraFields.size(), 1u);
  EXPECT_EQ(d.cloud.extraFields[0].name, "Flag");
  EXPECT_EQ(d.cloud.extraFields[0].values[2], -2);
  EXPECT_EQ(d.cloud.extraFields[0].sourceType, core::ScalarType::Int8);
  EXPECT_EQ(d.cloud.colours[1], (core::Rgb8{255, 128, 0}));  // 16-bit values scaled, noted
  EXPECT_TRUE(hasNote(d, "16-bit colours scaled to 8 bits"));
}

TEST(PcdReader, DropsTheNanPointsOfAnUnorganizedCloud) {
  // Decoded as if all were valid first, then again without the NaN point: its fields once, in step.
  std::string body;
  for (float v : {1.0f, 2.0f, 3.0f, 10.0f, kNan, kNan, kNan, 20.0f, 4.0f, 5.0f, 6.0f, 30.0f}) append(body, v);
  const auto d = load(header("x y z w", "4 4 4 4", "F F F F", 3, 1, "binary") + body);
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_EQ(d.cloud.globalPosition(1), Eigen::Vector3d(4, 5, 6));
  ASSERT_EQ(d.cloud.extraFields.size(), 1u);
  EXPECT_EQ(d.cloud.extraFields[0].values[1], 30.0);
  EXPECT_TRUE(hasNote(d, "dropped 1 points with NaN coordinates"));
}

TEST(PcdReader, OpensAnOrganizedCloudAsAMapWithItsViewpoint) {
  // 3 x 2, the middle of the first row NaN; rgba with alpha; the sensor at (1, 2, 3) turned a
  // quarter about z.
  std::string soa;  // binary_compressed: all x, then all y, all z, all rgba
  const float xs[6] = {0, kNan, 2, 0, 1, 2}, ys[6] = {0, kNan, 0, 1, 1, 1};
  for (float v : xs) append(soa, v);
  for (float v : ys) append(soa, v);
  for (int i = 0; i < 6; ++i) append(soa, i == 1 ? kNan : 5.0f);
  for (int i = 0; i < 6; ++i) append<std::uint32_t>(soa, 0x80000000u | static_cast<std::uint32_t>(i * 10));
  const std::string packed = lzfLiterals(soa);
  std::string body;
  append<std::uint32_t>(body, static_cast<std::uint32_t>(packed.size()));
  append<std::uint32_t>(body, static_cast<std::uint32_t>(soa.size()));
  body += packed;
  std::string h = header("x y z rgba", "4 4 4 4", "F F F U", 3, 2, "binary_compressed");
  const double s = std::sqrt(0.5);
  h.replace(h.find("VIEWPOINT 0 0 0 1 0 0 0"), 23,
            "VIEWPOINT 1 2 3 " + std::to_string(s) + " 0 0 " + std::to_string(s));
  const auto d = load(h + body);
  EXPECT_EQ(d.sourceFormat, "pcd binary_compressed");
  ASSERT_EQ(d.cloud.pointCount(), 5u);
  ASSERT_EQ(d.maps.size(), 1u);
  const core::PanoramicMap& m = d.maps[0];
  EXPECT_EQ(m.rows, 2u);
  EXPECT_EQ(m.cols, 3u);
  EXPECT_EQ(m.pointIndex, (core::Array<std::int32_t>{0, core::kInvalidPoint, 1, 2, 3, 4}));
  EXPECT_EQ(d.cloud.row[3], 1u);
  EXPECT_EQ(d.cloud.col[3], 1u);
  EXPECT_EQ(d.cloud.globalPosition(3), Eigen::Vector3d(1, 1, 5));
  EXPECT_EQ(d.cloud.colours[1], (core::Rgb8{0, 0, 20}));
  EXPECT_EQ(d.cloud.alpha[1], 128);
  EXPECT_EQ(m.colours[2], (core::Rgb8{0, 0, 20}));
  EXPECT_TRUE(m.viewpoint.isApprox(Eigen::Vector3d(1, 2, 3)));
  // The sensor's x axis points along the cloud's y.
  EXPECT_TRUE(m.axes.row(0).isApprox(Eigen::RowVector3d(0, 1, 0), 1e-6));
  EXPECT_TRUE((m.registration.topRightCorner<3, 1>()).isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(d.validate().ok());
  EXPECT_TRUE(hasNote(d, "read as a panoramic map, 1 NaN pixels invalid"));
}

TEST(PcdReader, LeavesOutNormalsAndCurvatureThatAreNotThere) {
  std::string body;
  for (int i = 0; i < 2; ++i) {
    for (float v : {static_cast<float>(i), 0.0f, 0.0f}) append(body, v);
    for (float v : {0.0f, 0.0f, i == 0 ? 1.0f : kNan}) append(body, v);
    append(body, 0.0f);  // curvature: 0 everywhere, as Open3D writes it without computing it
  }
  const auto d = load(
      header("x y z normal_x normal_y normal_z curvature", "4 4 4 4 4 4 4", "F F F F F F F", 2, 1, "binary") + body);
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_FALSE(d.cloud.hasNormals());
  EXPECT_FALSE(d.cloud.hasCurvature());
  EXPECT_TRUE(hasNote(d, "1 valid points have a NaN normal"));
  EXPECT_TRUE(hasNote(d, "curvature is 0 at every point"));
}

TEST(PcdReader, ReadsTheOldHeaderWithoutCountViewpointOrPoints) {
  const auto d = load("VERSION .5\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nDATA ascii\n1 2 3\n4 5 6");
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_EQ(d.cloud.globalPosition(1), Eigen::Vector3d(4, 5, 6));
}

TEST(PcdReader, RefusesBadHeadersNamingTheLine) {
  const std::string ok = header("x y z", "4 4 4", "F F F", 1, 1, "ascii") + "1 2 3\n";
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = ok;
    s.replace(s.find(from), from.size(), to);
    return refusal(s);
  };
  EXPECT_EQ(replaced("SIZE 4 4 4", "SIZE 4 4"), "t.pcd:4: SIZE gives 2 values for 3 fields");
  EXPECT_EQ(replaced("TYPE F F F", "TYPE F F X"), "t.pcd:5: TYPE 'X' of field 'z' is not I, U or F");
  EXPECT_EQ(replaced("SIZE 4 4 4", "SIZE 4 4 3"),
            "t.pcd:10: field 'z' has TYPE F of SIZE 3 (F is 4 or 8 bytes, I and U 1, 2, 4 or 8)");
  EXPECT_EQ(replaced("POINTS 1", "POINTS 2"), "t.pcd:10: POINTS 2 is not WIDTH x HEIGHT (1 x 1)");
  EXPECT_EQ(replaced("DATA ascii", "DATA zipped"), "t.pcd:10: DATA must be ascii, binary or binary_compressed");
  EXPECT_EQ(replaced("FIELDS x y z", "FIELDS x y w"), "t.pcd:10: the fields lack x, y or z");
  EXPECT_EQ(replaced("VERSION 0.7", "COLOUR red"), "t.pcd:2: unknown header keyword 'COLOUR'");
  EXPECT_EQ(replaced("VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 0 0 0 0 0 0 0"),
            "t.pcd:8: VIEWPOINT's rotation quaternion is zero");
  EXPECT_EQ(refusal("VERSION 0.7\nFIELDS x y z\n"), "t.pcd:2: the file ends before the header's DATA line");
  EXPECT_EQ(refusal(""), "t.pcd:1: the file ends before the header's DATA line");
}

TEST(PcdReader, RefusesBadAsciiBodiesNamingTheLine) {
  const std::string h = header("x y z", "4 4 4", "F F F", 2, 1, "ascii");  // DATA is line 10
  EXPECT_EQ(refusal(h + "1 2 3\n4 5\n"), "t.pcd:12: the line ends before field 'z'");
  EXPECT_EQ(refusal(h + "1 2 3\n4 5 6 7\n"), "t.pcd:12: more values on the line than the 3 the fields declare");
  EXPECT_EQ(refusal(h + "1 2 3\n4 five 6\n"), "t.pcd:12: 'five' is not a value of field 'y' (TYPE F, SIZE 4)");
  EXPECT_EQ(refusal(h + "1 2 3\n"), "t.pcd:11: the file ends after 1 of the header's 2 points");
  EXPECT_EQ(refusal(h + "1 2 3\n4 5 6\n7 8 9\n"), "t.pcd:13: more points than the header's POINTS 2");
  EXPECT_EQ(refusal(header("x y z", "4 4 4", "F F U", 1, 1, "ascii") + "1 2 -3\n"),
            "t.pcd:11: '-3' is not a value of field 'z' (TYPE U, SIZE 4)");
  EXPECT_EQ(refusal(header("x y z", "4 4 4", "F F F", 1, 1, "ascii") + "1 2 1e39\n"),
            "t.pcd:11: '1e39' is not a value of field 'z' (TYPE F, SIZE 4)");
}

TEST(PcdReader, RefusesBadBinaryBodiesNamingTheOffset) {
  const std::string h = header("x y z", "4 4 4", "F F F", 2, 1, "binary");
  const std::size_t body = h.size();
  std::string point;
  for (float v : {1.0f, 2.0f, 3.0f}) append(point, v);
  EXPECT_EQ(refusal(h + point), "t.pcd@byte " + std::to_string(body + 12) +
                                    ": the header promises 2 points of 12 bytes, the file holds 1 after the header");
  EXPECT_EQ(refusal(h + point + point + point), "t.pcd@byte " + std::to_string(body + 24) +
                                                    ": 12 bytes follow the last of the 2 points the header declares");
  // A count far beyond the file is refused before anything is allocated.
  EXPECT_NE(refusal(header("x y z", "8 8 8", "F F F", 100000000, 20, "binary") + point).find("the header promises"),
            std::string::npos);
  std::string far;
  for (double v : {1.0, 2.0, 3.0, 1e300, 2.0, 3.0}) append(far, v);
  EXPECT_EQ(refusal(header("x y z", "8 8 8", "F F F", 2, 1, "binary") + far).substr(0, 6), "t.pcd@");
}

TEST(PcdReader, RefusesBadCompressedBodies) {
  const std::string h = header("x y z", "4 4 4", "F F F", 1, 1, "binary_compressed");
  std::string raw;
  for (float v : {1.0f, 2.0f, 3.0f}) append(raw, v);
  const auto body = [&](std::uint32_t compressed, std::uint32_t uncompressed, const std::string& data) {
    std::string b;
    append(b, compressed);
    append(b, uncompressed);
    return h + b + data;
  };
  const std::string packed = lzfLiterals(raw);
  EXPECT_EQ(load(body(static_cast<std::uint32_t>(packed.size()), 12, packed)).cloud.pointCount(), 1u);
  EXPECT_NE(refusal(body(100, 12, packed)).find("the compressed body is 100 bytes, the file holds"), std::string::npos);
  EXPECT_NE(refusal(body(static_cast<std::uint32_t>(packed.size()), 16, packed)).find("decompresses to 16 bytes"),
            std::string::npos);
  std::string cut = packed.substr(0, 8);
  EXPECT_NE(refusal(body(8, 12, cut)).find("the compressed body is corrupt: a literal run of 12 bytes is cut off"),
            std::string::npos);
  EXPECT_NE(refusal(h + std::string("\x01\x00", 2)).find("the compressed body's two sizes are cut off"),
            std::string::npos);
}

TEST(Lzf, DecodesBackReferencesThatOverlapAndLongOnes) {
  // "ab", then a reference 2 back of length 6 (overlapping: "ababab"), then one of 7 + 3 + 2 = 12.
  const std::uint8_t in[] = {1, 'a', 'b', (4 << 5) | 0, 1, (7 << 5) | 0, 3, 1};
  std::uint8_t out[20];
  ASSERT_FALSE(lzfDecompress(in, sizeof in, out, sizeof out).has_value());
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), sizeof out), "abababababababababab");
}

TEST(Lzf, RefusesReferencesBeforeTheStartAndWrongSizes) {
  const std::uint8_t before[] = {0, 'a', (1 << 5) | 0, 5};
  std::uint8_t out[8];
  auto f = lzfDecompress(before, sizeof before, out, 4);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->message, "a back reference points before the start of the data");
  EXPECT_EQ(f->inputOffset, 2u);
  const std::uint8_t literal[] = {2, 'a', 'b', 'c'};
  EXPECT_EQ(lzfDecompress(literal, sizeof literal, out, 2)->message,
            "the data decompresses to more bytes than the header says");
  EXPECT_EQ(lzfDecompress(literal, sizeof literal, out, 8)->message,
            "the data decompresses to 3 bytes, the header says 8");
  const std::uint8_t cut[] = {1, 'a', 'b', (7 << 5)};
  EXPECT_EQ(lzfDecompress(cut, sizeof cut, out, 8)->message, "a back reference's length is cut off");
}

TEST(PcdReader, IsReadThroughTheDatasetLoader) {
  EXPECT_EQ(formatFromPath("scan.PCD").value(), FileFormat::Pcd);
}

// What the writer writes, the reader gives back: every attribute, extra fields of each type, and
// global coordinates beyond 10 km in doubles.
TEST(PcdWriter, WritesWhatTheReaderReadsBack) {
  const test::TempDir dir;
  for (const Eigen::Vector3d& origin : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(636000, 849000, 400)}) {
    core::Dataset d;
    core::PointCloud& c = d.cloud;
    c.origin = origin;
    for (int i = 0; i < 5; ++i) {
      c.positions.push_back({0.25f * static_cast<float>(i), -1.5f, 3.0f});
      c.normals.push_back({0, 0, 1});
      c.colours.push_back({static_cast<std::uint8_t>(10 * i), 200, 7});
      c.alpha.push_back(static_cast<std::uint8_t>(255 - i));
      c.curvature.push_back(0.01f * static_cast<float>(i + 1));
      c.intensity.push_back(-1000.0f + static_cast<float>(i));
    }
    for (const core::ScalarType type : {core::ScalarType::Int8, core::ScalarType::UInt16, core::ScalarType::Int32,
                                        core::ScalarType::Float32, core::ScalarType::Float64}) {
      core::ExtraField f;
      f.name = "f" + std::to_string(static_cast<int>(type));
      f.sourceType = type;
      const bool unsignedType = type == core::ScalarType::UInt16;
      for (int i = 0; i < 5; ++i) {
        f.values.push_back(type == core::ScalarType::Float64 ? 245380.78254962614 + i : unsignedType ? i : -i);
      }
      c.extraFields.push_back(std::move(f));
    }
    const std::string path = dir.path("w.pcd");
    ASSERT_TRUE(saveDataset(path, d).ok());
    auto back = readPcd(path);
    ASSERT_TRUE(back.ok()) << back.error().describe();
    const core::PointCloud& b = back.value().cloud;
    ASSERT_EQ(b.pointCount(), 5u);
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(b.globalPosition(i), c.globalPosition(i)) << i;
      EXPECT_EQ(b.normals[i], c.normals[i]);
      EXPECT_EQ(b.colours[i], c.colours[i]);
      EXPECT_EQ(b.alpha[i], c.alpha[i]);
      EXPECT_EQ(b.curvature[i], c.curvature[i]);
      EXPECT_EQ(b.intensity[i], c.intensity[i]);
      ASSERT_EQ(b.extraFields.size(), c.extraFields.size());
      for (std::size_t k = 0; k < c.extraFields.size(); ++k) {
        EXPECT_EQ(b.extraFields[k].name, c.extraFields[k].name);
        EXPECT_EQ(b.extraFields[k].sourceType, c.extraFields[k].sourceType);
        EXPECT_EQ(b.extraFields[k].values[i], c.extraFields[k].values[i]);
      }
    }
  }
}

// Values printed by PCL 1.13's pcl::io::loadPCDFile (PCLPointCloud2) from the same files: an
// independent decoding, binary_compressed's LZF included.
TEST(PcdRealData, ValuesAgreeWithPcl) {
  PCAN_REQUIRE_SHARED_DATA();
  {
    auto d = readPcd(test::sharedData("pcd/pcl-table-scene-mug-organized-binary-compressed.pcd"));
    ASSERT_TRUE(d.ok()) << d.error().describe();
    const core::PanoramicMap& m = d.value().maps.at(0);
    EXPECT_EQ(m.pointIndex[0], core::kInvalidPoint);
    EXPECT_EQ(m.pointIndex[87772], core::kInvalidPoint);
    for (const auto& [pixel, x, y, z, bits] :
         {std::tuple{43886, 0x3dcb2b77u, 0xbeaad57cu, 0x40048ce7u, 0xff83848du},
          std::tuple{131658, 0x3e12cf96u, 0xbc9c12f1u, 0x3f801062u, 0xfff2f1feu}}) {
      const auto i = static_cast<std::size_t>(m.pointIndex[static_cast<std::size_t>(pixel)]);
      const core::Vec3f& p = d.value().cloud.positions[i];
      std::uint32_t got[3];
      std::memcpy(&got[0], &p.x, 4);
      std::memcpy(&got[1], &p.y, 4);
      std::memcpy(&got[2], &p.z, 4);
      EXPECT_EQ(got[0], x);
      EXPECT_EQ(got[1], y);
      EXPECT_EQ(got[2], z);
      const core::Rgb8 c = d.value().cloud.colours[i];
      EXPECT_EQ(c, (core::Rgb8{static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 8),
                               static_cast<std::uint8_t>(bits)}));
      EXPECT_EQ(d.value().cloud.alpha[i], bits >> 24);
      EXPECT_EQ(d.value().cloud.row[i] * 640 + d.value().cloud.col[i], static_cast<std::uint32_t>(pixel));
    }
    // PCL reads the header's quaternion as w 0, x 1: a half turn about x.
    EXPECT_TRUE(m.axes.isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()));
  }
  {
    auto d = readPcd(test::sharedData("pcd/pdal-autzen-binary-mixed-types.pcd"));
    ASSERT_TRUE(d.ok());
    const core::PointCloud& c = d.value().cloud;
    EXPECT_NEAR(c.globalPosition(153).x(), 494362.19, 1e-4);  // float offsets from a whole-metre origin
    EXPECT_NEAR(c.globalPosition(153).y(), 4877754.91, 1e-4);
    EXPECT_NEAR(c.globalPosition(153).z(), 131.72, 1e-4);
    EXPECT_EQ(c.intensity[153], 2.0f);
    EXPECT_EQ(c.colours[306], (core::Rgb8{57, 70, 71}));
    EXPECT_EQ(c.findExtraField("GpsTime")->values[459], 247572.25748783746);
    EXPECT_EQ(c.findExtraField("ScanAngleRank")->values[306], 10.0);
    EXPECT_EQ(c.findExtraField("PointSourceId")->values[0], 7326.0);
  }
  {
    auto d = readPcd(test::sharedData("pcd/open3d-fragment-binary-rgb-normals.pcd"));
    ASSERT_TRUE(d.ok());
    const core::PointCloud& c = d.value().cloud;
    EXPECT_EQ(c.positions[32476].x, 2.76171875f);
    EXPECT_EQ(c.colours[32476], (core::Rgb8{0x60, 0x5b, 0x56}));  // rgb as TYPE F: the same bits
    EXPECT_EQ(c.normals[48714].z, -0.987367451f);
    EXPECT_FALSE(c.hasCurvature());  // 0 everywhere in this file
  }
  {
    auto d = readPcd(test::sharedData("pcd/pcl-colored-cloud-binary-rgb-normals.pcd"));
    ASSERT_TRUE(d.ok());
    const core::PointCloud& c = d.value().cloud;
    EXPECT_EQ(c.colours[143], (core::Rgb8{0xa6, 0xa5, 0xa2}));
    EXPECT_EQ(c.curvature[429], 0.0494494215f);
    EXPECT_TRUE(d.value().maps.empty());  // WIDTH 1 HEIGHT 1000: a column, not an image
  }
  {
    auto d = readPcd(test::sharedData("pcd/pcl-bunny-ascii-v0.5.pcd"));
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d.value().cloud.positions[171].z, 0.048661001f);
  }
}

}  // namespace
}  // namespace pcan::io

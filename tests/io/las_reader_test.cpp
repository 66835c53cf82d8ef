#include "io/las/las_reader.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <tuple>

#include "io/dataset_io.h"
#include "io/las/las_writer.h"
#include "io/pcd/pcd_reader.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

// A LAS file built byte by byte from the specification's tables (independent of the reader).
class LasBuilder {
 public:
  LasBuilder(int minor, int format, int recordBytes) : m_minor(minor), m_format(format), m_record(recordBytes) {}

  void scale(double x, double y, double z) { m_scale = {x, y, z}; }
  void offset(double x, double y, double z) { m_offset = {x, y, z}; }
  void vlr(const std::string& user, std::uint16_t id, const std::string& data) {
    std::string v(54, '\0');
    std::memcpy(&v[2], user.data(), std::min<std::size_t>(16, user.size()));
    put(v, 18, id);
    put(v, 20, static_cast<std::uint16_t>(data.size()));
    m_vlrs += v + data;
    ++m_vlrCount;
  }
  // A record of m_record bytes, zero beyond what the caller writes.
  std::string& point() {
    m_points.emplace_back(static_cast<std::size_t>(m_record), '\0');
    return m_points.back();
  }
  std::string bytes(std::uint32_t legacyCount = 0xFFFFFFFF) const {
    const std::size_t headerBytes = m_minor >= 4 ? 375 : m_minor == 3 ? 235 : 227;
    std::string h(headerBytes, '\0');
    std::memcpy(&h[0], "LASF", 4);
    h[24] = 1;
    h[25] = static_cast<char>(m_minor);
    put(h, 94, static_cast<std::uint16_t>(headerBytes));
    put(h, 96, static_cast<std::uint32_t>(headerBytes + m_vlrs.size()));
    put(h, 100, m_vlrCount);
    h[104] = static_cast<char>(m_format);
    put(h, 105, static_cast<std::uint16_t>(m_record));
    put(h, 107, legacyCount == 0xFFFFFFFF ? static_cast<std::uint32_t>(m_points.size()) : legacyCount);
    for (int a = 0; a < 3; ++a) {
      put(h, static_cast<std::size_t>(131 + 8 * a), m_scale[static_cast<std::size_t>(a)]);
      put(h, static_cast<std::size_t>(155 + 8 * a), m_offset[static_cast<std::size_t>(a)]);
      put(h, static_cast<std::size_t>(179 + 16 * a), 1.0);  // max
      put(h, static_cast<std::size_t>(187 + 16 * a), 0.0);  // min
    }
    if (m_minor >= 4) put(h, 247, static_cast<std::uint64_t>(m_points.size()));
    std::string out = h + m_vlrs;
    for (const std::string& p : m_points) out += p;
    return out;
  }

  template <typename T>
  static void put(std::string& s, std::size_t at, T v) {
    std::memcpy(&s[at], &v, sizeof v);
  }

 private:
  int m_minor, m_format, m_record;
  std::array<double, 3> m_scale{0.01, 0.01, 0.01}, m_offset{0, 0, 0};
  std::string m_vlrs;
  std::uint32_t m_vlrCount = 0;
  std::vector<std::string> m_points;
};

core::Dataset load(const std::string& bytes) {
  auto r = readLasBuffer(bytes.data(), bytes.size(), "t.las");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
  return r.ok() ? std::move(r.value()) : core::Dataset{};
}

std::string refusal(const std::string& bytes) {
  auto r = readLasBuffer(bytes.data(), bytes.size(), "t.las");
  return r.ok() ? "read" : r.error().describe();
}

// A record field's value; one the reader left out must be one its note says is zero everywhere.
double extra(const core::Dataset& d, const char* name, std::size_t i) {
  if (const core::ExtraField* f = d.cloud.findExtraField(name)) return f->values[i];
  const auto note = std::find_if(d.notes.begin(), d.notes.end(), [&](const std::string& n) {
    return n.starts_with("fields zero in every point, not kept: ") && n.find(name) != std::string::npos;
  });
  EXPECT_NE(note, d.notes.end()) << name << " is neither kept nor noted as zero";
  return note != d.notes.end() ? 0 : -1;
}

TEST(LasReader, ReadsALegacyFormatWithColourAndGpsTime) {
  LasBuilder b(2, 3, 34);
  b.scale(0.01, 0.01, 0.001);
  b.offset(600000, 800000, 0);
  std::string& p = b.point();
  LasBuilder::put(p, 0, std::int32_t{123456});  // 601234.56
  LasBuilder::put(p, 4, std::int32_t{-5});      // 799999.95
  LasBuilder::put(p, 8, std::int32_t{431660});  // 431.66
  LasBuilder::put(p, 12, std::uint16_t{143});
  p[14] = static_cast<char>(1 | (2 << 3) | (1 << 6));  // return 1 of 2, scan direction 1
  p[15] = static_cast<char>(6 | (1 << 7));             // building, withheld
  p[16] = static_cast<char>(-9);
  p[17] = 42;
  LasBuilder::put(p, 18, std::uint16_t{7326});
  LasBuilder::put(p, 20, 245380.78254962614);
  LasBuilder::put(p, 28, std::uint16_t{68});
  LasBuilder::put(p, 30, std::uint16_t{77});
  LasBuilder::put(p, 32, std::uint16_t{88});
  const auto d = load(b.bytes());
  ASSERT_EQ(d.cloud.pointCount(), 1u);
  EXPECT_EQ(d.sourceFormat, "las 1.2 format 3");
  EXPECT_NEAR(d.cloud.globalPosition(0).x(), 601234.56, 1e-6);
  EXPECT_NEAR(d.cloud.globalPosition(0).y(), 799999.95, 1e-6);
  EXPECT_NEAR(d.cloud.globalPosition(0).z(), 431.66, 1e-6);
  EXPECT_EQ(d.cloud.intensity[0], 143.0f);
  EXPECT_EQ(d.cloud.colours[0], (core::Rgb8{68, 77, 88}));  // 8-bit values in 16 bits stay
  EXPECT_EQ(extra(d, "ReturnNumber", 0), 1);
  EXPECT_EQ(extra(d, "NumberOfReturns", 0), 2);
  EXPECT_EQ(extra(d, "ScanDirectionFlag", 0), 1);
  EXPECT_EQ(extra(d, "EdgeOfFlightLine", 0), 0);
  EXPECT_EQ(extra(d, "Classification", 0), 6);
  EXPECT_EQ(extra(d, "ClassFlags", 0), 4);
  EXPECT_EQ(extra(d, "ScanAngleRank", 0), -9);
  EXPECT_EQ(extra(d, "UserData", 0), 42);
  EXPECT_EQ(extra(d, "PointSourceId", 0), 7326);
  EXPECT_EQ(extra(d, "GpsTime", 0), 245380.78254962614);
}

TEST(LasReader, ReadsThe14FormatsAndTheirExtraBytes) {
  LasBuilder b(4, 8, 38 + 4);
  // Extra bytes: a scaled uint16 "height" (0.01 m), then a 2-array of int8 "pair".
  std::string descriptors(2 * 192, '\0');
  descriptors[2] = 3;
  descriptors[3] = 8;  // scale given
  std::memcpy(&descriptors[4], "height", 6);
  LasBuilder::put(descriptors, 112, 0.01);
  descriptors[192 + 2] = 12;  // types 11-20: 2-arrays of types 1-10 (12: 2 x char)
  std::memcpy(&descriptors[192 + 4], "pair", 4);
  b.vlr("LASF_Projection", 34735, std::string(8, '\0'));
  b.vlr("LASF_Spec", 4, descriptors);
  for (int i = 0; i < 2; ++i) {
    std::string& p = b.point();
    LasBuilder::put(p, 0, std::int32_t{100 * i});
    p[14] = static_cast<char>(3 | (5 << 4));             // return 3 of 5
    p[15] = static_cast<char>(8 | (2 << 4) | (1 << 7));  // overlap, channel 2, edge
    p[16] = 2;                                           // ground
    LasBuilder::put(p, 18, std::int16_t{-1500});         // -9 degrees
    LasBuilder::put(p, 22, 1.5e8);
    LasBuilder::put(p, 30, std::uint16_t{65535});  // 16-bit colour
    LasBuilder::put(p, 32, std::uint16_t{32768});
    LasBuilder::put(p, 36, std::uint16_t{999});  // near infrared
    LasBuilder::put(p, 38, std::uint16_t{1234});
    p[40] = static_cast<char>(-3);
    p[41] = 7;
  }
  const auto d = load(b.bytes(0));  // the legacy count 0: the 64-bit one holds it
  ASSERT_EQ(d.cloud.pointCount(), 2u);
  EXPECT_EQ(d.cloud.globalPosition(1).x(), 1.0);
  EXPECT_EQ(extra(d, "ReturnNumber", 1), 3);
  EXPECT_EQ(extra(d, "NumberOfReturns", 1), 5);
  EXPECT_EQ(extra(d, "ClassFlags", 1), 8);
  EXPECT_EQ(extra(d, "ScanChannel", 1), 2);
  EXPECT_EQ(extra(d, "EdgeOfFlightLine", 1), 1);
  EXPECT_EQ(extra(d, "Classification", 1), 2);
  EXPECT_NEAR(extra(d, "ScanAngleRank", 1), -9.0, 1e-12);
  EXPECT_EQ(extra(d, "GpsTime", 1), 1.5e8);
  EXPECT_EQ(d.cloud.colours[1], (core::Rgb8{255, 128, 0}));
  EXPECT_EQ(extra(d, "Infrared", 1), 999);
  EXPECT_NEAR(extra(d, "height", 1), 12.34, 1e-12);
  EXPECT_EQ(extra(d, "pair_0", 1), -3);
  EXPECT_EQ(extra(d, "pair_1", 1), 7);
  EXPECT_EQ(d.notes.front(), "16-bit colours scaled to 8 bits");
}

TEST(LasReader, RefusesBadFilesNamingTheOffset) {
  LasBuilder b(2, 1, 28);
  b.point();
  const std::string good = b.bytes();
  EXPECT_EQ(load(good).cloud.pointCount(), 1u);
  const auto changed = [&](std::size_t at, const std::string& bytes) {
    std::string s = good;
    s.replace(at, bytes.size(), bytes);
    return refusal(s);
  };
  EXPECT_EQ(changed(0, "LASG"), "t.las@byte 0: not a LAS file: it does not begin with \"LASF\"");
  EXPECT_EQ(changed(24, std::string("\x02", 1)), "t.las@byte 24: LAS version 2.2 (1.0 to 1.4 are read)");
  EXPECT_EQ(changed(104, std::string("\x83", 1)),
            "t.las@byte 104: the points are LAZ-compressed (point format byte 131): LASzip is not available here; "
            "decompress the file first (laszip, PDAL)");
  EXPECT_EQ(changed(104, std::string("\x0b", 1)), "t.las@byte 104: point format 11 (0 to 10 exist)");
  EXPECT_EQ(changed(105, std::string("\x14\x00", 2)),
            "t.las@byte 105: records of 20 bytes are shorter than point format 1's 28");
  EXPECT_EQ(changed(107, std::string("\x03\x00\x00\x00", 4)),
            "t.las@byte 255: the header promises 3 points of 28 bytes, the file holds 1");
  EXPECT_EQ(changed(131, std::string(8, '\0')), "t.las@byte 131: the x scale or offset is zero or not finite");
  EXPECT_EQ(changed(94, std::string("\x10\x00", 2)),
            "t.las@byte 94: the header size 16 is below LAS 1.2's 227 or beyond the file");
  EXPECT_EQ(changed(100, std::string("\x01", 1)), "t.las@byte 227: VLR 0 of 1 runs into the point data");
  EXPECT_EQ(refusal(good.substr(0, 100)), "t.las@byte 100: the file ends inside the 227-byte header");
  LasBuilder z(2, 1, 28);
  z.vlr("laszip encoded", 22204, std::string(4, '\0'));
  z.point();
  EXPECT_EQ(refusal(z.bytes()),
            "t.las@byte 227: the file carries LASzip's VLR: compressed points, not read here (decompress it first)");
  LasBuilder counts(4, 6, 30);
  counts.point();
  EXPECT_EQ(refusal(counts.bytes(7)), "t.las@byte 247: the 64-bit point count 1 disagrees with the legacy one 7");
}

TEST(LasReader, IsReadThroughTheDatasetLoaderLazIncluded) {
  EXPECT_EQ(formatFromPath("survey.LAS").value(), FileFormat::Las);
  EXPECT_EQ(formatFromPath("survey.laz").value(), FileFormat::Las);  // refused by the reader, saying why
}

// What the writer writes, the reader reads back: LAS fields, colour, intensity, extra fields of
// each type as extra bytes; positions to the millimetre of the format's integers.
TEST(LasWriter, WritesWhatTheReaderReadsBack) {
  const test::TempDir dir;
  core::Dataset d;
  core::PointCloud& c = d.cloud;
  c.origin = {636000, 849000, 400};
  const auto field = [&](const char* name, core::ScalarType type, auto value) {
    core::ExtraField f;
    f.name = name;
    f.sourceType = type;
    for (int i = 0; i < 4; ++i) f.values.push_back(value(i));
    c.extraFields.push_back(std::move(f));
  };
  for (int i = 0; i < 4; ++i) {
    c.positions.push_back({0.125f * static_cast<float>(i), -2.5f, 1000.0f});
    c.colours.push_back({static_cast<std::uint8_t>(60 * i), 255, 1});
    c.intensity.push_back(static_cast<float>(1000 * i));
  }
  using core::ScalarType;
  field("ReturnNumber", ScalarType::UInt8, [](int i) { return 1 + i % 2; });
  field("NumberOfReturns", ScalarType::UInt8, [](int) { return 2; });
  field("Classification", ScalarType::UInt8, [](int i) { return 2 + i; });
  field("ScanAngleRank", ScalarType::Float32, [](int i) { return -0.006 * 100 * i; });
  field("GpsTime", ScalarType::Float64, [](int i) { return 245380.78254962614 + i; });
  field("PointSourceId", ScalarType::UInt16, [](int i) { return 7326 + i; });
  field("height", ScalarType::Float32, [](int i) { return 0.5f * static_cast<float>(i); });
  field("count", ScalarType::Int16, [](int i) { return -i; });
  const std::string path = dir.path("w.las");
  ASSERT_TRUE(saveDataset(path, d).ok());
  auto back = readLas(path);
  ASSERT_TRUE(back.ok()) << back.error().describe();
  const core::PointCloud& b = back.value().cloud;
  EXPECT_EQ(back.value().sourceFormat, "las 1.4 format 7");
  ASSERT_EQ(b.pointCount(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR((b.globalPosition(i) - c.globalPosition(i)).norm(), 0, 5e-4) << i;
    EXPECT_EQ(b.colours[i], c.colours[i]);
    EXPECT_EQ(b.intensity[i], c.intensity[i]);
    for (const core::ExtraField& f : c.extraFields) {
      const core::ExtraField* g = b.findExtraField(f.name);
      ASSERT_NE(g, nullptr) << f.name;
      EXPECT_NEAR(g->values[i], f.values[i], f.name == std::string("ScanAngleRank") ? 1e-9 : 0) << f.name << " " << i;
    }
  }
  // PTX's intensities in [0, 1] and Leica's -2048..2047 fill LAS's 16 bits.
  for (const auto& [written, read] : {std::pair{std::vector<float>{0.0f, 0.5f, 1.0f}, std::vector<float>{0, 32768, 65535}},
                                      std::pair{std::vector<float>{-2048, 0, 2047}, std::vector<float>{0, 32768, 65520}}}) {
    core::Dataset e;
    for (float v : written) {
      e.cloud.positions.push_back({0, 0, 0});
      e.cloud.intensity.push_back(v);
    }
    ASSERT_TRUE(saveDataset(dir.path("i.las"), e).ok());
    auto r = readLas(dir.path("i.las"));
    ASSERT_TRUE(r.ok());
    for (std::size_t i = 0; i < read.size(); ++i) EXPECT_EQ(r.value().cloud.intensity[i], read[i]) << written[i];
  }
  // A standard label name is its ASPRS class; the others are not.
  EXPECT_EQ(standardLasClass("Ground"), 2);
  EXPECT_EQ(standardLasClass("high_vegetation"), 5);
  EXPECT_EQ(standardLasClass("chair"), 0);
}

// A LAS read and written again gives the same values field for field (laspy's format 7 file).
TEST(LasRealData, ReadWrittenAndReadAgainIsTheSame) {
  PCAN_REQUIRE_SHARED_DATA();
  const test::TempDir dir;
  auto first = readLas(test::sharedData("las/laspy-1.4-pdrf7-rgb.las"));
  ASSERT_TRUE(first.ok());
  ASSERT_TRUE(saveDataset(dir.path("again.las"), first.value()).ok());
  auto again = readLas(dir.path("again.las"));
  ASSERT_TRUE(again.ok()) << again.error().describe();
  const core::PointCloud& a = first.value().cloud;
  const core::PointCloud& b = again.value().cloud;
  ASSERT_EQ(a.pointCount(), b.pointCount());
  for (std::size_t i = 0; i < a.pointCount(); ++i) {
    ASSERT_LT((a.globalPosition(i) - b.globalPosition(i)).norm(), 1e-3) << i;
    ASSERT_EQ(a.colours[i], b.colours[i]);
    ASSERT_EQ(a.intensity[i], b.intensity[i]);
    for (const core::ExtraField& f : a.extraFields) ASSERT_EQ(b.findExtraField(f.name)->values[i], f.values[i]) << f.name;
  }
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// PDAL wrote autzen's 1065 points both as this LAS and as a PCD (../shared/data/PROVENANCE.md): its
// decoding of the LAS, in the PCD, must be ours, attribute by attribute. Positions are checked
// against the LAS's own integers (the PCD is in another projection).
TEST(LasRealData, AgreesWithPdalsDecodingOfTheSamePoints) {
  PCAN_REQUIRE_SHARED_DATA();
  const std::string lasPath = test::sharedData("las/pdal-1.2-pdrf3-rgb-header-padding.las");
  auto las = readLas(lasPath);
  auto pcd = readPcd(test::sharedData("pcd/pdal-autzen-binary-mixed-types.pcd"));
  ASSERT_TRUE(las.ok() && pcd.ok());
  const core::PointCloud& a = las.value().cloud;
  const core::PointCloud& b = pcd.value().cloud;
  EXPECT_EQ(las.value().notes.front(), "fields zero in every point, not kept: EdgeOfFlightLine, ClassFlags");
  ASSERT_EQ(a.pointCount(), b.pointCount());
  const std::string raw = fileBytes(lasPath);
  double scale[3], offset[3];
  std::memcpy(scale, raw.data() + 131, 24);
  std::memcpy(offset, raw.data() + 155, 24);
  const std::size_t first = 229;  // the offset to point data, 2 bytes after the header
  for (std::size_t i = 0; i < a.pointCount(); ++i) {
    for (int k = 0; k < 3; ++k) {
      std::int32_t v;
      std::memcpy(&v, raw.data() + first + i * 34 + 4 * static_cast<std::size_t>(k), 4);
      // Float offsets from the bounds' centre, 2.2 km away at most: half a float step is 0.12 mm.
      ASSERT_NEAR(a.globalPosition(i)[k], v * scale[k] + offset[k], 1.25e-4) << i;
    }
    ASSERT_EQ(a.colours[i], b.colours[i]) << i;
    ASSERT_EQ(a.intensity[i], b.intensity[i]) << i;
    for (const char* name : {"ReturnNumber", "NumberOfReturns", "ScanDirectionFlag", "EdgeOfFlightLine",
                             "Classification", "ScanAngleRank", "UserData", "PointSourceId", "GpsTime"}) {
      ASSERT_EQ(extra(las.value(), name, i), b.findExtraField(name)->values[i]) << name << " " << i;
    }
  }
}

TEST(LasRealData, EveryFileLoadsWithItsCounts) {
  PCAN_REQUIRE_SHARED_DATA();
  for (const auto& [path, points, format] :
       {std::tuple{"las/laspy-1.1-pdrf1.las", 1065u, "las 1.1 format 1"},
        std::tuple{"las/laspy-1.3-pdrf1-vegetation.las", 10683u, "las 1.3 format 1"},
        std::tuple{"las/laspy-1.4-pdrf7-rgb.las", 22600u, "las 1.4 format 7"},
        std::tuple{"las/pdal-1.4-pdrf3-extrabytes.las", 1065u, "las 1.4 format 3"},
        std::tuple{"las/pdal-1.4-pdrf6.las", 1000u, "las 1.4 format 6"}}) {
    auto d = readDataset({test::sharedData(path)});
    ASSERT_TRUE(d.ok()) << d.error().describe();
    EXPECT_EQ(d.value().cloud.pointCount(), points) << path;
    EXPECT_EQ(d.value().sourceFormat, format);
    EXPECT_TRUE(d.value().validate().ok());
  }
  // The extra bytes of PDAL's file repeat the standard fields: colours, return flags, intensity, time.
  auto d = readLas(test::sharedData("las/pdal-1.4-pdrf3-extrabytes.las"));
  ASSERT_TRUE(d.ok());
  const core::PointCloud& c = d.value().cloud;
  for (std::size_t i = 0; i < c.pointCount(); ++i) {
    ASSERT_EQ(c.findExtraField("Colors_0")->values[i], c.colours[i].r);
    ASSERT_EQ(c.findExtraField("Flags_1")->values[i], c.findExtraField("NumberOfReturns")->values[i]);
    ASSERT_EQ(c.findExtraField("Intensity")->values[i], c.intensity[i]);
    ASSERT_EQ(c.findExtraField("Time")->values[i], std::floor(c.findExtraField("GpsTime")->values[i]));
  }
}

}  // namespace
}  // namespace pcan::io

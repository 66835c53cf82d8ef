#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <tuple>
#include <filesystem>

#include "io/common/mapped_file.h"
#include "io/packet/labelling_files.h"
#include "io/packet/pcf.h"
#include "io/ply/ply_reader.h"
#include "io/ply/ply_writer.h"
#include "io/ptx/ptx_reader.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

template <typename A>
bool sameBytes(const A& a, const A& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(typename A::value_type)) == 0);
}

void expectBitIdentical(const core::PointCloud& a, const core::PointCloud& b) {
  ASSERT_EQ(a.pointCount(), b.pointCount());
  EXPECT_EQ(std::memcmp(a.origin.data(), b.origin.data(), sizeof(double) * 3), 0);
  EXPECT_TRUE(sameBytes(a.positions, b.positions));
  EXPECT_TRUE(sameBytes(a.normals, b.normals));
  EXPECT_TRUE(sameBytes(a.colours, b.colours));
  EXPECT_TRUE(sameBytes(a.alpha, b.alpha));
  EXPECT_TRUE(sameBytes(a.intensity, b.intensity));
  EXPECT_TRUE(sameBytes(a.curvature, b.curvature));
  EXPECT_TRUE(sameBytes(a.scanIndex, b.scanIndex));
  EXPECT_TRUE(sameBytes(a.row, b.row));
  EXPECT_TRUE(sameBytes(a.col, b.col));
  ASSERT_EQ(a.extraFields.size(), b.extraFields.size());
  for (std::size_t k = 0; k < a.extraFields.size(); ++k) {
    EXPECT_EQ(a.extraFields[k].name, b.extraFields[k].name);
    EXPECT_TRUE(sameBytes(a.extraFields[k].values, b.extraFields[k].values));
  }
}

void expectBitIdentical(const core::PanoramicMap& a, const core::PanoramicMap& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.cols, b.cols);
  EXPECT_EQ(a.registration, b.registration);
  EXPECT_EQ(a.viewpoint, b.viewpoint);
  EXPECT_EQ(a.axes, b.axes);
  EXPECT_EQ(a.hasColour, b.hasColour);
  EXPECT_TRUE(sameBytes(a.colours, b.colours));
  EXPECT_TRUE(sameBytes(a.intensity, b.intensity));
  EXPECT_TRUE(sameBytes(a.pointIndex, b.pointIndex));
}

TEST(Packet, PtxSetRoundTripsBitIdentical) {
  PCAN_REQUIRE_SHARED_DATA();
  test::TempDir dir;
  auto original = readPtx({test::sharedData("ptx/pdal-two-scans-scaled-transform-no-final-eol.ptx"),
                           test::sharedData("ptx/pdal-complex-transform-invalid-points.ptx")});
  ASSERT_TRUE(original.ok());
  std::vector<std::string> pmfs;
  ASSERT_TRUE(writePacket(dir.path("room.pcf"), original.value(), &pmfs).ok());
  EXPECT_EQ(pmfs, (std::vector<std::string>{dir.path("room_map0.pmf"), dir.path("room_map1.pmf"),
                                            dir.path("room_map2.pmf")}));
  auto back = readPacket(dir.path("room.pcf"));
  ASSERT_TRUE(back.ok()) << back.error().describe();
  expectBitIdentical(original.value().cloud, back.value().cloud);
  ASSERT_EQ(back.value().maps.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) expectBitIdentical(original.value().maps[k], back.value().maps[k]);
}

TEST(Packet, PlyToPacketToPlyKeepsEveryValue) {
  PCAN_REQUIRE_SHARED_DATA();
  test::TempDir dir;
  // assimp's pond has normals, colours and an extra 'psz' property; the BE file has doubles.
  for (const char* name : {"ply/assimp-pond-binary-le-points-normals-colors.ply",
                           "ply/happly-platonic-shelf-binary-big-endian-double.ply"}) {
    auto ply = readPly(test::sharedData(name));
    ASSERT_TRUE(ply.ok());
    ASSERT_TRUE(writePacket(dir.path("p.pcf"), ply.value()).ok());
    auto packet = readPacket(dir.path("p.pcf"));
    ASSERT_TRUE(packet.ok());
    expectBitIdentical(ply.value().cloud, packet.value().cloud);
    ASSERT_TRUE(writePly(dir.path("p.ply"), packet.value().cloud).ok());
    auto again = readPly(dir.path("p.ply"));
    ASSERT_TRUE(again.ok());
    expectBitIdentical(ply.value().cloud, again.value().cloud);
  }
}

// Files above 256 MiB are mapped a stretch at a time and given back as they are read (issue 16);
// here every file is read that way and must give the values a whole mapping gives.
TEST(Packet, FilesReadPageByPageGiveTheSameValues) {
  test::TempDir dir;
  core::Dataset d;
  d.cloud = test::makeRandomCloud(300'000, 5);  // 37 blocks of the PLY reader: two stretches
  ASSERT_TRUE(writePly(dir.path("big.ply"), d.cloud).ok());
  ASSERT_TRUE(writePacket(dir.path("big.pcf"), d).ok());
  auto ply = readPly(dir.path("big.ply"));
  auto packet = readPacket(dir.path("big.pcf"));
  ASSERT_TRUE(ply.ok() && packet.ok());
  MappedFile::setPagedAbove(4096);
  auto pagedPly = readPly(dir.path("big.ply"));
  auto pagedPacket = readPacket(dir.path("big.pcf"));
  MappedFile::setPagedAbove(std::size_t{256} << 20);
  ASSERT_TRUE(pagedPly.ok()) << pagedPly.error().describe();
  ASSERT_TRUE(pagedPacket.ok()) << pagedPacket.error().describe();
  expectBitIdentical(ply.value().cloud, pagedPly.value().cloud);
  expectBitIdentical(packet.value().cloud, pagedPacket.value().cloud);
  expectBitIdentical(d.cloud, pagedPacket.value().cloud);
}

// Read page by page, a truncated file gives the error a whole mapping gives (file and offset), and
// so does a PLY whose rows hold a point that is not finite: its slow path, which finds the row,
// reads the rows again after they were given back.
TEST(Packet, CorruptFilesReadPageByPageGiveTheSameAnswers) {
  test::TempDir dir;
  core::Dataset d;
  d.cloud = test::makeRandomCloud(300'000, 6);
  d.cloud.positions[250'000].x = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(writePly(dir.path("nan.ply"), d.cloud).ok());
  d.cloud.positions[250'000].x = 1.0f;
  ASSERT_TRUE(writePacket(dir.path("cut.pcf"), d).ok());
  ASSERT_TRUE(writePly(dir.path("cut.ply"), d.cloud).ok());
  for (const char* name : {"cut.ply", "cut.pcf"}) {
    const std::string bytes = test::readBytes(dir.path(name));
    test::writeBytes(dir.path(name), bytes.substr(0, bytes.size() * 3 / 5));
  }
  const auto readAll = [&] {
    return std::tuple(readPly(dir.path("nan.ply")), readPly(dir.path("cut.ply")), readPacket(dir.path("cut.pcf")));
  };
  auto [nan, cutPly, cutPcf] = readAll();
  MappedFile::setPagedAbove(4096);
  auto [pagedNan, pagedCutPly, pagedCutPcf] = readAll();
  MappedFile::setPagedAbove(std::size_t{256} << 20);
  ASSERT_FALSE(nan.ok() || pagedNan.ok() || cutPly.ok() || pagedCutPly.ok() || cutPcf.ok() || pagedCutPcf.ok());
  EXPECT_EQ(pagedNan.error().describe(), nan.error().describe());
  EXPECT_NE(nan.error().describe().find("250000"), std::string::npos) << nan.error().describe();
  EXPECT_EQ(pagedCutPly.error().describe(), cutPly.error().describe());
  EXPECT_EQ(pagedCutPcf.error().describe(), cutPcf.error().describe());
  EXPECT_NE(cutPcf.error().describe().find("cut.pcf"), std::string::npos) << cutPcf.error().describe();
}

TEST(Packet, SaveLoadSaveGivesIdenticalFiles) {
  PCAN_REQUIRE_SHARED_DATA();
  test::TempDir dir;
  auto d = readPtx({test::sharedData("ptx/pdal-autzen-15x71-rgb.ptx")});
  ASSERT_TRUE(d.ok());
  ASSERT_TRUE(writePacket(dir.path("a.pcf"), d.value()).ok());
  auto back = readPacket(dir.path("a.pcf"));
  ASSERT_TRUE(back.ok());
  test::TempDir second;
  ASSERT_TRUE(writePacket(second.path("a.pcf"), back.value()).ok());
  EXPECT_TRUE(test::readBytes(dir.path("a.pcf")) == test::readBytes(second.path("a.pcf")));
  EXPECT_TRUE(test::readBytes(dir.path("a_map0.pmf")) == test::readBytes(second.path("a_map0.pmf")));
}

// ---- corrupt packets --------------------------------------------------------------------------

class CorruptPacket : public ::testing::Test {
 protected:
  void SetUp() override {
    auto d = readPtx({test::testData("valid/ptx_two_scans_two_sizes.ptx")});
    ASSERT_TRUE(d.ok());
    ASSERT_TRUE(writePacket(m_dir.path("c.pcf"), d.value()).ok());
    m_pcf = test::readBytes(m_dir.path("c.pcf"));
    m_pmf = test::readBytes(m_dir.path("c_map1.pmf"));
  }
  std::string pcfError(const std::string& bytes) {
    std::vector<std::string> names;
    auto r = readPcfBuffer(bytes.data(), bytes.size(), "c.pcf", names);
    return r.ok() ? "accepted" : r.error().describe();
  }
  std::string pmfError(const std::string& bytes) {
    auto r = readPmfBuffer(bytes.data(), bytes.size(), "c.pmf");
    return r.ok() ? "accepted" : r.error().describe();
  }
  test::TempDir m_dir;
  std::string m_pcf, m_pmf;
};

TEST_F(CorruptPacket, RejectsWrongMagic) {
  std::string bytes = m_pcf;
  bytes[0] = 'X';
  EXPECT_EQ(pcfError(bytes), "c.pcf@byte 0: not a PCF file (no 'PCAN_PCF' tag at the start)");
  EXPECT_EQ(pmfError(m_pcf), "c.pmf@byte 0: not a PMF file (no 'PCAN_PMF' tag at the start)");
}

TEST_F(CorruptPacket, RejectsNewerVersion) {
  std::string bytes = m_pcf;
  bytes[8] = 9;
  EXPECT_EQ(pcfError(bytes),
            "c.pcf@byte 8: PCF version 9 is not supported (this build reads up to 1; written by a newer version?)");
}

TEST_F(CorruptPacket, RejectsLyingPointCountBeforeAllocating) {
  std::string bytes = m_pcf;
  const std::uint64_t lying = 1ull << 30;
  std::memcpy(bytes.data() + 16, &lying, 8);
  EXPECT_EQ(pcfError(bytes).substr(0, 42), "c.pcf@byte 84: point arrays: 1073741824 en");
}

// Point ids are 32-bit: a count beyond them is refused as such, not wrapped.
TEST_F(CorruptPacket, RejectsAPointCountBeyondThe32BitIds) {
  std::string bytes = m_pcf;
  const std::uint64_t huge = 1ull << 40;
  std::memcpy(bytes.data() + 16, &huge, 8);
  EXPECT_EQ(pcfError(bytes),
            "c.pcf@byte 24: point count 1099511627776 exceeds the 2147483647 points a dataset can hold");
}

TEST_F(CorruptPacket, RejectsLyingPixelCount) {
  std::string bytes = m_pmf;
  const std::uint32_t rows = 1u << 30;
  std::memcpy(bytes.data() + 16, &rows, 4);
  EXPECT_NE(pmfError(bytes).find("pixels (rows x cols): 3221225472 entries of 11 bytes do not fit"), std::string::npos)
      << pmfError(bytes);
}

TEST_F(CorruptPacket, EveryPrefixIsRejected) {
  for (std::size_t n = 0; n < m_pcf.size(); ++n) {
    EXPECT_NE(pcfError(m_pcf.substr(0, n)), "accepted") << n;
  }
  for (std::size_t n = 0; n < m_pmf.size(); ++n) {
    EXPECT_NE(pmfError(m_pmf.substr(0, n)), "accepted") << n;
  }
}

TEST_F(CorruptPacket, RejectsPointIdOutOfRangeInMap) {
  // Point ids in the last PMF's pixels refer to points 2 and 3; make one point far past the end.
  std::string bytes = m_pmf;
  const std::int32_t bad = 99;
  std::memcpy(bytes.data() + bytes.size() - 4, &bad, 4);
  test::writeBytes(m_dir.path("c_map1.pmf"), bytes);
  auto r = readPacket(m_dir.path("c.pcf"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().describe(), m_dir.path("c.pcf") + ": map '" +
                                      test::testData("valid/ptx_two_scans_two_sizes.ptx") +
                                      "#1' pixel refers to point 99 of 4");
}

TEST_F(CorruptPacket, MissingPmfIsNamed) {
  std::filesystem::remove(m_dir.path("c_map0.pmf"));
  auto r = readPacket(m_dir.path("c.pcf"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().path, m_dir.path("c_map0.pmf"));
}

// ---- GLF + SLF --------------------------------------------------------------------------------

core::Labelling sampleLabelling() {
  core::Labelling l;
  core::GroupRecord wall;
  wall.id = 3;
  wall.name = "Plane_0";
  wall.label = "wall";
  wall.colour = {10, 200, 30};
  wall.isLocked = true;
  wall.primitive = core::Primitive{core::PrimitiveType::Plane, {0, 0, 1, -2.5, 0, 0, 0, 0}};
  wall.invalidPixels = {{0, 1}, {1, 1}};
  core::GroupRecord pipe;
  pipe.id = 9;
  pipe.name = "pipe A";
  pipe.label = "pipe";
  pipe.isVisible = false;
  pipe.isSelected = true;
  pipe.primitive = core::Primitive{core::PrimitiveType::Cylinder, {1, 2, 3, 0, 0, 1, 0.05, 0}};
  core::GroupRecord wall2 = wall;
  wall2.id = 11;
  wall2.name = "Group_11";
  wall2.isLocked = false;
  wall2.primitive.reset();
  wall2.invalidPixels.clear();
  core::GroupRecord unlabelled;
  unlabelled.id = 12;
  unlabelled.name = "Group_12";
  l.groups = {wall, pipe, wall2, unlabelled};
  l.pointGroup = {3, core::kNoGroup, 9, 11, 12};
  return l;
}

TEST(LabellingFiles, RoundTripTheWholeGroupState) {
  test::TempDir dir;
  const auto l = sampleLabelling();
  ASSERT_TRUE(writeLabelling(dir.path("a.glf"), dir.path("a.slf"), l).ok());
  auto back = readLabelling(dir.path("a.glf"), dir.path("a.slf"), 5, {4, 3});
  ASSERT_TRUE(back.ok()) << back.error().describe();
  EXPECT_TRUE(back.value() == l);
}

TEST(LabellingFiles, RejectsSlfThatDisagreesWithGroups) {
  test::TempDir dir;
  auto l = sampleLabelling();
  ASSERT_TRUE(writeLabelling(dir.path("a.glf"), dir.path("a.slf"), l).ok());
  // Point 1 is in no group, so its label must be "none"; give it label 0 instead.
  std::string slf = test::readBytes(dir.path("a.slf"));
  const std::uint32_t zero = 0;
  std::memcpy(slf.data() + slf.size() - 16, &zero, 4);
  test::writeBytes(dir.path("a.slf"), slf);
  auto r = readLabelling(dir.path("a.glf"), dir.path("a.slf"), 5, {4, 3});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().describe(), dir.path("a.slf") + "@byte " + std::to_string(slf.size() - 16) +
                                      ": point 1 has label id 0 but its group implies 4294967295");
}

TEST(LabellingFiles, RejectsLabellingForAnotherDataset) {
  test::TempDir dir;
  ASSERT_TRUE(writeLabelling(dir.path("a.glf"), dir.path("a.slf"), sampleLabelling()).ok());
  auto r = readLabelling(dir.path("a.glf"), dir.path("a.slf"), 6, {4, 3});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().describe(), dir.path("a.glf") + ": labelling has 5 point entries for 6 points");
}

TEST(LabellingFiles, EveryPrefixOfGlfIsRejected) {
  test::TempDir dir;
  ASSERT_TRUE(writeLabelling(dir.path("a.glf"), dir.path("a.slf"), sampleLabelling()).ok());
  const std::string glf = test::readBytes(dir.path("a.glf"));
  for (std::size_t n = 0; n < glf.size(); ++n) EXPECT_FALSE(readGlfBuffer(glf.data(), n, "a.glf").ok()) << n;
  auto full = readGlfBuffer(glf.data(), glf.size(), "a.glf");
  ASSERT_TRUE(full.ok());
  const std::string slf = test::readBytes(dir.path("a.slf"));
  for (std::size_t n = 0; n < slf.size(); ++n) {
    auto copy = full.value();
    EXPECT_FALSE(applySlfBuffer(slf.data(), n, "a.slf", copy).ok()) << n;
  }
}

}  // namespace
}  // namespace pcan::io

namespace pcan::io {
namespace {

// tests/data/make_fixtures.py wrote these GLF/SLF bytes from docs/formats.md alone.
TEST(LabellingFiles, ReadsFilesWrittenFromTheSpecification) {
  auto packet = readPacket(test::testData("valid/packet_two_scans.pcf"));
  ASSERT_TRUE(packet.ok()) << packet.error().describe();
  auto l = readLabelling(test::testData("valid/packet_two_scans.glf"), test::testData("valid/packet_two_scans.slf"),
                         packet.value().cloud.pointCount(), {2, 3});
  ASSERT_TRUE(l.ok()) << l.error().describe();
  ASSERT_EQ(l.value().groups.size(), 2u);
  const auto& plane = l.value().groups[0];
  EXPECT_EQ(plane.id, 5u);
  EXPECT_EQ(plane.name, "Plane_0");
  EXPECT_EQ(plane.label, "floor");
  EXPECT_EQ(plane.colour, (core::Rgb8{10, 20, 30}));
  EXPECT_TRUE(plane.isLocked);
  EXPECT_TRUE(plane.isVisible);
  EXPECT_FALSE(plane.isSelected);
  ASSERT_TRUE(plane.primitive.has_value());
  EXPECT_EQ(plane.primitive->type, core::PrimitiveType::Plane);
  EXPECT_EQ(plane.primitive->parameters[3], -0.5);
  EXPECT_EQ(plane.invalidPixels, (std::vector<core::InvalidPixelRef>{{1, 1}}));
  const auto& ball = l.value().groups[1];
  EXPECT_EQ(ball.label, "");
  EXPECT_FALSE(ball.isLocked);
  EXPECT_TRUE(ball.isSelected);
  EXPECT_EQ(ball.primitive->type, core::PrimitiveType::Sphere);
  EXPECT_EQ(l.value().pointGroup, (core::Array<std::uint32_t>{5, core::kNoGroup, 8, 5}));
}

}  // namespace
}  // namespace pcan::io

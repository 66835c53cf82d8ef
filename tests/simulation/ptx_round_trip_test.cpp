// The PTX writer, checked by reading its files back with readPtx and against the simulation that
// produced the data (tests/simulation because the simulator is the data source).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "io/ptx/ptx_reader.h"
#include "io/ptx/ptx_writer.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "support/test_support.h"

namespace pcan {
namespace {

core::Dataset simulatedScans(int count) {
  simulation::ScanSettings s;
  s.rows = 40;
  s.cols = 80;
  auto r = simulation::simulateScans(simulation::makeFurnishedRoom(2), simulation::furnishedRoomScanners(count, 2), s);
  EXPECT_TRUE(r.ok());
  return std::move(r.value().dataset);
}

void expectSameScans(const core::Dataset& written, const core::Dataset& read) {
  ASSERT_EQ(read.maps.size(), written.maps.size());
  ASSERT_EQ(read.cloud.pointCount(), written.cloud.pointCount());
  for (std::size_t m = 0; m < written.maps.size(); ++m) {
    const core::PanoramicMap &a = written.maps[m], &b = read.maps[m];
    ASSERT_EQ(b.rows, a.rows);
    ASSERT_EQ(b.cols, a.cols);
    EXPECT_LT((b.registration - a.registration).norm(), 1e-15);
    EXPECT_LT((b.viewpoint - a.viewpoint).norm(), 1e-15);
    EXPECT_LT((b.axes - a.axes).norm(), 1e-15);
    EXPECT_TRUE(b.hasColour);
    for (std::uint64_t k = 0; k < a.pixelCount(); ++k) {
      ASSERT_EQ(b.pointIndex[k], a.pointIndex[k]) << "pixel " << k;
      ASSERT_EQ(b.colours[k], a.colours[k]) << "pixel " << k;
      ASSERT_NEAR(b.intensity[k], a.intensity[k], 5.1e-5) << "pixel " << k;  // 4 decimals
    }
  }
  for (std::size_t i = 0; i < written.cloud.pointCount(); ++i) {
    // Six decimals in the scan frame, then float offsets: a few micrometres.
    ASSERT_LT((read.cloud.globalPosition(i) - written.cloud.globalPosition(i)).norm(), 5e-6) << "point " << i;
    ASSERT_EQ(read.cloud.scanIndex[i], written.cloud.scanIndex[i]);
    ASSERT_EQ(read.cloud.row[i], written.cloud.row[i]);
    ASSERT_EQ(read.cloud.col[i], written.cloud.col[i]);
  }
}

TEST(PtxWriter, ScansReadBackAsWritten) {
  const core::Dataset d = simulatedScans(2);
  test::TempDir dir;
  ASSERT_TRUE(io::writePtx(dir.path("both.ptx"), d).ok());
  auto both = io::readPtx({dir.path("both.ptx")});
  ASSERT_TRUE(both.ok()) << both.error().describe();
  expectSameScans(d, both.value());
  // One file per scan, read together, gives the same dataset.
  for (std::size_t m = 0; m < 2; ++m) {
    io::PtxWriteOptions o;
    o.maps = {m};
    ASSERT_TRUE(io::writePtx(dir.path("scan_" + std::to_string(m) + ".ptx"), d, o).ok());
  }
  auto separate = io::readPtx({dir.path("scan_0.ptx"), dir.path("scan_1.ptx")});
  ASSERT_TRUE(separate.ok());
  expectSameScans(d, separate.value());
}

TEST(PtxWriter, WritesLeicaStyleHeaderAndInvalidPixels) {
  const core::Dataset d = simulatedScans(1);
  test::TempDir dir;
  ASSERT_TRUE(io::writePtx(dir.path("s.ptx"), d).ok());
  std::ifstream in(dir.path("s.ptx"));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line) && lines.size() < 10) lines.push_back(line);
  EXPECT_EQ(lines[0], "80");  // columns first
  EXPECT_EQ(lines[1], "40");
  // Line 9 (the matrix's last line) holds the translation and a 1.
  std::istringstream last(lines[9]);
  double x, y, z, w;
  last >> x >> y >> z >> w;
  EXPECT_EQ(Eigen::Vector3d(x, y, z), d.maps[0].viewpoint);
  EXPECT_EQ(w, 1.0);
  // Row 0 of the first column looks 60 degrees down: the floor (a valid point), and somewhere an
  // invalid pixel is written the way Leica writes one.
  std::ifstream again(dir.path("s.ptx"));
  std::string all((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("\n0 0 0 0.5 0 0 0\n"), std::string::npos);
}

TEST(PtxWriter, RefusesMissingMapsAndLeavesNoFile) {
  core::Dataset d = simulatedScans(1);
  test::TempDir dir;
  io::PtxWriteOptions o;
  o.maps = {3};
  auto s = io::writePtx(dir.path("x.ptx"), d, o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "no panoramic map 3");
  EXPECT_FALSE(std::filesystem::exists(dir.path("x.ptx")));
  core::Dataset empty;
  EXPECT_EQ(io::writePtx(dir.path("y.ptx"), empty).error().message, "no panoramic map to write as PTX");
}

}  // namespace
}  // namespace pcan

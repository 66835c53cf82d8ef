// Runs the real pcannotate binary: exit codes, messages and outputs as a user sees them.
#include <gtest/gtest.h>
#include <zlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "cli/cli_support.h"
#include "io/common/json_value.h"
#include "io/dataset_io.h"
#include "io/packet/labelling_files.h"
#include "io/packet/pcf.h"
#include "io/ply/ply_reader.h"
#include "io/ptx/ptx_reader.h"
#include "support/test_support.h"

namespace pcan::cli {
namespace {

TEST(Pcannotate, InfoJsonReportsScansAndOriginalCoordinates) {
  PCAN_REQUIRE_SHARED_DATA();
  const auto file = test::sharedData("ptx/pdal-two-scans-scaled-transform-no-final-eol.ptx");
  const auto r = run("info --json " + file);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"format\":\"ptx\""), std::string::npos);
  EXPECT_NE(r.output.find("\"points\":8"), std::string::npos);
  EXPECT_NE(r.output.find("\"scans\":[{\"name\":\"" + file + "#0\",\"rows\":2,\"cols\":2,\"valid\":4,\"invalid\":0}"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("\"bbox\":{\"min\":[636699.38"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"properties\":[\"x\",\"y\",\"z\",\"intensity\",\"scan\",\"row\",\"col\"]"),
            std::string::npos);
}

TEST(Pcannotate, InfoJsonForSeveralFilesIsAnArray) {
  const auto r =
      run("info --json " + test::testData("valid/ply_ascii_crlf.ply") + " " + test::testData("valid/ptx_xyz_only.ptx"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.front(), '[');
  EXPECT_NE(r.output.find("\"scans\":[]"), std::string::npos);
}

TEST(Pcannotate, BadInputExitsNonZeroWithPositionedMessage) {
  const auto file = test::testData("invalid/ply_non_numeric_ascii.ply");
  const auto r = run("info " + file);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "pcannotate: " + file + ":9: property 'y' value 'five' is not a valid float\n");
}

TEST(Pcannotate, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run("frobnicate").status, 2);
  EXPECT_EQ(run("convert").status, 2);
  EXPECT_EQ(run("info /no/such/file.ply").status, 2);
}

TEST(Pcannotate, UnknownOutputFormatListsTheKnownOnes) {
  test::TempDir dir;
  const auto r = run("convert " + test::testData("valid/ptx_xyz_only.ptx") + " -o " + dir.path("x.e58"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("unknown extension '.e58'; known: .ply, .ptx, .pcf"), std::string::npos) << r.output;
}

TEST(Pcannotate, ConvertsPtxSetToPacketAndPly) {
  PCAN_REQUIRE_SHARED_DATA();
  test::TempDir dir;
  const auto a = test::sharedData("ptx/pdal-two-scans-scaled-transform-no-final-eol.ptx");
  const auto b = test::sharedData("ptx/pdal-autzen-15x71-rgb.ptx");
  auto r = run("convert -q " + a + " " + b + " -o " + dir.path("set.pcf"));
  ASSERT_EQ(r.status, 0) << r.output;
  auto packet = io::readPacket(dir.path("set.pcf"));
  ASSERT_TRUE(packet.ok()) << packet.error().describe();
  EXPECT_EQ(packet.value().maps.size(), 3u);
  EXPECT_EQ(packet.value().cloud.pointCount(), 1073u);

  r = run("convert -q " + dir.path("set.pcf") + " -o " + dir.path("set.ply") + " --ascii");
  ASSERT_EQ(r.status, 0) << r.output;
  auto ply = io::readPly(dir.path("set.ply"));
  ASSERT_TRUE(ply.ok());
  EXPECT_EQ(ply.value().sourceFormat, "ply ascii");
  ASSERT_EQ(ply.value().cloud.pointCount(), 1073u);
  // Georeferenced coordinates come back to the millimetre through ascii PLY.
  EXPECT_NEAR((ply.value().cloud.globalPosition(8) - Eigen::Vector3d(637012.24, 849028.31, 431.66)).norm(), 0, 1e-3);
  // Scan grid columns survive as extra fields, so labels can be mapped back to pixels.
  ASSERT_NE(ply.value().cloud.findExtraField("row"), nullptr);
}

TEST(Pcannotate, ToOptionOverridesTheExtension) {
  test::TempDir dir;
  const auto in = test::testData("valid/ply_binary_be_all_types.ply");
  auto r = run("convert -q " + in + " -o " + dir.path("cloud.dat") + " --to ply --ascii");
  ASSERT_EQ(r.status, 0) << r.output;
  auto back = io::readPly(dir.path("cloud.dat"));
  ASSERT_TRUE(back.ok()) << back.error().describe();
  EXPECT_EQ(back.value().sourceFormat, "ply ascii");
  EXPECT_EQ(back.value().cloud.pointCount(), 2u);
  r = run("convert -q " + in + " -o " + dir.path("x.dat") + " --to e58");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "pcannotate: unknown format 'e58'; known formats: ply, ptx, pcf, pcd, pts, xyz (txt, csv, asc), las, e57\n");
}

TEST(Pcannotate, Ptx2plyWritesOrientedNormals) {
  test::TempDir dir;
  const auto r = run("ptx2ply -q " + dir.path("room.ply") + " " + PCAN_SAMPLE_PTX);
  ASSERT_EQ(r.status, 0) << r.output;
  auto ply = io::readPly(dir.path("room.ply"));
  ASSERT_TRUE(ply.ok());
  const auto& c = ply.value().cloud;
  ASSERT_TRUE(c.hasNormals());
  ASSERT_TRUE(c.hasCurvature());
  ASSERT_TRUE(c.hasColours());
  // Floor points (z = 0 in the sample room, walls at x = +-3, y = +-2.5) away from the walls must
  // have normals pointing up, toward the scanners.
  std::size_t floor = 0, up = 0;
  for (std::size_t i = 0; i < c.pointCount(); ++i) {
    const Eigen::Vector3d p = c.globalPosition(i);
    if (std::abs(p.z()) < 0.01 && std::abs(p.x()) < 2.7 && std::abs(p.y()) < 2.2) {
      ++floor;
      up += c.normals[i].z > 0.9f;
    }
  }
  ASSERT_GT(floor, 500u);
  EXPECT_GT(static_cast<double>(up) / static_cast<double>(floor), 0.95);
}

TEST(Pcannotate, NormalsKeepsExistingNormalsUnlessAskedToRecompute) {
  PCAN_REQUIRE_SHARED_DATA();
  test::TempDir dir;
  const auto in = test::sharedData("ply/assimp-pond-binary-le-points-normals-colors.ply");
  auto original = io::readPly(in);
  ASSERT_TRUE(original.ok());
  ASSERT_EQ(run("normals -q " + in + " -o " + dir.path("kept.ply")).status, 0);
  auto kept = io::readPly(dir.path("kept.ply"));
  ASSERT_TRUE(kept.ok());
  EXPECT_TRUE(kept.value().cloud.normals == original.value().cloud.normals);
  EXPECT_EQ(run("normals " + in + " -o " + dir.path("x.ply") + " --viewpoint 1,2").status, 2);
}

// A floor (z = 0) and a dome (the upper part of a sphere of radius 0.3 m) written with every
// normal wrong (+x): --recompute must give the analytic normals back, within a few degrees and
// turned toward the viewpoint above, at every point away from the floor's rim.
TEST(Pcannotate, RecomputedNormalsMatchTheSurfacesTheyWereSampledFrom) {
  test::TempDir dir;
  struct Sample {
    Eigen::Vector3d p, n;
  };
  std::vector<Sample> samples;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) samples.push_back({{-1.2 + 0.008 * i, -0.4 + 0.008 * j, 0}, {0, 0, 1}});
  }
  const Eigen::Vector3d centre(0.6, 0, 0);
  for (int a = 0; a < 60; ++a) {  // polar angle up to 70 degrees, about 8 mm apart on the sphere
    const double polar = 70.0 * std::numbers::pi / 180.0 * (a + 0.5) / 60.0;
    const int around = std::max(6, static_cast<int>(2 * std::numbers::pi * 0.3 * std::sin(polar) / 0.008));
    for (int b = 0; b < around; ++b) {
      const double azimuth = 2 * std::numbers::pi * b / around;
      const Eigen::Vector3d n(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar));
      samples.push_back({centre + 0.3 * n, n});
    }
  }
  std::string ply = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(samples.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
                    "property float nz\nend_header\n";
  char line[128];
  for (const Sample& s : samples) {
    std::snprintf(line, sizeof line, "%.6f %.6f %.6f 1 0 0\n", s.p.x(), s.p.y(), s.p.z());
    ply += line;
  }
  test::writeBytes(dir.path("wrong.ply"), ply);
  const auto r = run("normals -q --recompute --viewpoint 0,0,5 " + dir.path("wrong.ply") + " -o " + dir.path("new.ply"));
  ASSERT_EQ(r.status, 0) << r.output;
  auto back = io::readPly(dir.path("new.ply"));
  ASSERT_TRUE(back.ok()) << back.error().describe();
  const auto& c = back.value().cloud;
  ASSERT_EQ(c.pointCount(), samples.size());
  ASSERT_TRUE(c.hasCurvature());
  std::size_t checked = 0, within3Deg = 0, facing = 0;
  double worstDeg = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3d& p = samples[i].p;
    const bool rim = p.z() == 0 && (p.x() < -1.17 || p.x() > -0.44 || std::abs(p.y()) > 0.37);
    if (rim) continue;  // a plane's edge has half a neighbourhood: its normal is still fine, but not the point here
    ++checked;
    const Eigen::Vector3d n = Eigen::Vector3d(c.normals[i].x, c.normals[i].y, c.normals[i].z).normalized();
    const double deg = std::acos(std::clamp(std::abs(n.dot(samples[i].n)), 0.0, 1.0)) * 180 / std::numbers::pi;
    worstDeg = std::max(worstDeg, deg);
    within3Deg += deg <= 3;
    facing += n.dot(samples[i].n) > 0;
  }
  std::printf("%zu points checked: %zu within 3 degrees of the surface's normal, worst %.2f degrees, %zu facing up\n",
              checked, within3Deg, worstDeg, facing);
  EXPECT_GE(static_cast<double>(within3Deg), 0.995 * static_cast<double>(checked));
  EXPECT_EQ(facing, checked);
}

TEST(Pcannotate, FailedConvertLeavesExistingOutputAlone) {
  test::TempDir dir;
  test::writeBytes(dir.path("keep.ply"), "precious");
  const auto r = run("convert " + test::testData("invalid/ply_truncated_binary.ply") + " -o " + dir.path("keep.ply"));
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(test::readBytes(dir.path("keep.ply")), "precious");
}

}  // namespace
}  // namespace pcan::cli

namespace pcan::cli {
namespace {

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Pcannotate, SimulateWritesAPtxSetWithItsTruth) {
  test::TempDir dir;
  const auto r = run("simulate -q -o " + dir.path("room") + " --scans 2 --rows 40 --cols 80 --seed 5");
  ASSERT_EQ(r.status, 0) << r.output;
  auto scans = io::readPtx({dir.path("room/scan_0.ptx"), dir.path("room/scan_1.ptx")});
  ASSERT_TRUE(scans.ok()) << scans.error().describe();
  ASSERT_EQ(scans.value().maps.size(), 2u);
  EXPECT_EQ(scans.value().maps[1].cols, 80u);
  EXPECT_EQ(fileBytes(dir.path("room/scan_1.truth")).size(), 40u * 80u * 4u);
  EXPECT_NE(fileBytes(dir.path("room/truth.json")).find("\"primitive\": \"torus\""), std::string::npos);
  // The same seed writes the same bytes; all scans in one file with --single-file.
  ASSERT_EQ(run("simulate -q -o " + dir.path("again") + " --scans 2 --rows 40 --cols 80 --seed 5").status, 0);
  EXPECT_EQ(fileBytes(dir.path("room/scan_0.ptx")), fileBytes(dir.path("again/scan_0.ptx")));
  ASSERT_EQ(run("simulate -q -o " + dir.path("one") + " --scans 2 --rows 40 --cols 80 --seed 5 --single-file").status,
            0);
  auto one = io::readPtx({dir.path("one/scans.ptx")});
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one.value().cloud.pointCount(), scans.value().cloud.pointCount());
  EXPECT_NE(fileBytes(dir.path("one/truth.json")).find("\"ptx\": \"scans.ptx\", \"scanInFile\": 1"), std::string::npos);
}

TEST(Pcannotate, SimulateNamesAnOutputItCannotCreate) {
  test::TempDir dir;
  { std::ofstream(dir.path("taken")) << "a file"; }
  const auto r = run("simulate -q -o " + dir.path("taken") + "/room --rows 10 --cols 10");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("cannot create " + dir.path("taken") + "/room"), std::string::npos) << r.output;
}

TEST(Pcannotate, NormalsOfAPlyWithoutThemArePropagatedOrTurnedTowardAViewpoint) {
  test::TempDir dir;
  ASSERT_EQ(run("simulate -q -o " + dir.path("room") + " --scans 1 --rows 100 --cols 200").status, 0);
  ASSERT_EQ(run("convert -q " + dir.path("room/scan_0.ptx") + " -o " + dir.path("plain.ply")).status, 0);
  auto plain = io::readPly(dir.path("plain.ply"));
  ASSERT_TRUE(plain.ok());
  ASSERT_FALSE(plain.value().cloud.hasNormals());  // convert keeps what the file holds
  const auto r = run("normals " + dir.path("plain.ply") + " -o " + dir.path("propagated.ply") + " --min-radius 0");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("oriented by propagation"), std::string::npos) << r.output;
  ASSERT_EQ(
      run("normals -q " + dir.path("plain.ply") + " -o " + dir.path("viewed.ply") + " --viewpoint 4,3,1.5").status, 0);
  auto viewed = io::readPly(dir.path("viewed.ply"));
  ASSERT_TRUE(viewed.ok());
  // Toward (4, 3, 1.5), inside the room: floor normals point up.
  std::size_t floor = 0, up = 0;
  const auto& c = viewed.value().cloud;
  for (std::size_t i = 0; i < c.pointCount(); ++i) {
    if (std::abs(c.globalPosition(i).z()) > 0.01) continue;
    ++floor;
    up += c.normals[i].z > 0;
  }
  ASSERT_GT(floor, 1000u);
  EXPECT_GT(static_cast<double>(up) / static_cast<double>(floor), 0.99);
  EXPECT_EQ(run("normals -q " + dir.path("plain.ply") + " -o " + dir.path("x.ply") + " --radius -1").status, 2);
}

// The 2 x 2 PTX fixture: pixel (0,0) rgb (1,2,3) and (1,1) rgb (4,5,6) are points 0 and 1; the
// invalid pixels (1,0) and (0,1) are black. By hand: seed to black 3.74, seed to (4,5,6) 5.20,
// black to (4,5,6) 8.77.
TEST(Pcannotate, SelectRegionPrintsPointsAndInvalidPixels) {
  const auto file = test::testData("valid/ptx_crlf_short_invalid_lines.ptx");
  auto r = run("select region --seed 0,0 --threshold 4 --json " + file);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "{\"points\":[0],\"invalidPixels\":[[0,1],[1,0]]}\n");
  r = run("select region --seed 0,0 --threshold 5.2 " + file);
  EXPECT_EQ(r.output, "0\n1\n");
  r = run("select region --seed 0,0 --threshold 3 --count " + file);
  EXPECT_EQ(r.output, "1\n");
  r = run("select region --seed 2,0 --threshold 3 " + file);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("outside the 2 x 2 map"), std::string::npos) << r.output;
  EXPECT_EQ(run("select region --seed 0,x --threshold 3 " + file).status, 2);
}

// A 0.3 m box on a 2 x 2 m floor, with exact normals: in cluster mode a click on the box takes it
// all but its bottom 2 cm (within the floor plane's reach); in smooth mode a click on its top takes
// the top face, whose edges stop the growth.
TEST(Pcannotate, SelectObjectByClusterAndBySmoothSurface) {
  test::TempDir dir;
  std::string ply, cluster, top;
  std::size_t count = 0, topCount = 0, seed = 0;
  const auto add = [&](double x, double y, double z, int nx, int ny, int nz, bool onBox) {
    char line[96];
    std::snprintf(line, sizeof line, "%.3f %.3f %.3f %d %d %d\n", x, y, z, nx, ny, nz);
    ply += line;
    if (onBox && z > 0.02) cluster += std::to_string(count) + "\n";
    if (onBox && z > 0.3) {
      top += std::to_string(count) + "\n";
      if (topCount++ == 15 * 31 + 15) seed = count;
    }
    ++count;
  };
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) add(-1 + 0.02 * i, -1 + 0.02 * j, 0, 0, 0, 1, false);
  }
  for (int i = 0; i < 31; ++i) {
    for (int j = 0; j < 31; ++j) {
      const double a = 0.01 * i, b = 0.005 + 0.01 * j;  // sides from 5 mm to 295 mm: none 2 cm high
      if (j < 30) {
        add(a, 0, b, 0, -1, 0, true);
        add(a, 0.3, b, 0, 1, 0, true);
        add(0, a, b, -1, 0, 0, true);
        add(0.3, a, b, 1, 0, 0, true);
      }
      add(a, 0.01 * j, 0.305, 0, 0, 1, true);
    }
  }
  const std::string file = dir.path("box.ply");
  test::writeBytes(file, "ply\nformat ascii 1.0\nelement vertex " + std::to_string(count) +
                             "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty "
                             "float ny\nproperty float nz\nend_header\n" + ply);
  auto r = run("select object --mode cluster --seed " + std::to_string(seed) + " -q " + file);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, cluster);
  // The file's exact normals are kept and only the curvature is estimated (the file has none): the
  // growth takes the whole top face and never goes over its edges.
  r = run("select object --seed " + std::to_string(seed) + " -q " + file);
  ASSERT_EQ(r.status, 0) << r.output;
  std::istringstream selected(r.output);
  std::size_t inTop = 0;
  for (std::string id; std::getline(selected, id);) {
    EXPECT_NE(("\n" + top).find("\n" + id + "\n"), std::string::npos) << id;
    ++inTop;
  }
  std::printf("%zu of the top's %zu points\n", inTop, topCount);
  EXPECT_GE(static_cast<double>(inTop), 0.95 * static_cast<double>(topCount));
  EXPECT_EQ(run("select object --seed " + std::to_string(count) + " -q " + file).status, 1);  // no such point
  EXPECT_EQ(run("select object --seed 0 --mode blob -q " + file).status, 2);
}

// Against a brute-force scan of the same file in the global frame.
// On the bundled sample scan (so a clone without the corpus runs it too).
TEST(Pcannotate, SelectBoxAndSphereMatchBruteForce) {
  const std::string file = PCAN_SAMPLE_PTX;
  auto d = io::readDataset({file});
  ASSERT_TRUE(d.ok());
  const auto& c = d.value().cloud;
  const auto [lo, hi] = c.localBounds();
  const Eigen::Vector3d mid = c.origin + (0.5f * (lo + hi)).cast<double>();
  const double half = 0.2 * static_cast<double>((hi - lo).norm()), radius = 1.3 * half;
  std::string box, sphere;
  for (std::uint32_t i = 0; i < c.pointCount(); ++i) {
    const Eigen::Vector3d p = c.globalPosition(i);
    if (((p - mid).array().abs() <= half).all()) box += std::to_string(i) + "\n";
    if ((p - mid).norm() <= radius) sphere += std::to_string(i) + "\n";
  }
  ASSERT_FALSE(box.empty());
  char args[512];
  std::snprintf(args, sizeof args, "select box --min %.17g,%.17g,%.17g --max %.17g,%.17g,%.17g -q %s", mid.x() - half,
                mid.y() - half, mid.z() - half, mid.x() + half, mid.y() + half, mid.z() + half, file.c_str());
  auto r = run(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, box);
  std::snprintf(args, sizeof args, "select sphere --center %.17g,%.17g,%.17g --radius %.17g -q %s", mid.x(), mid.y(),
                mid.z(), radius, file.c_str());
  r = run(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, sphere);
  std::snprintf(args, sizeof args,
                "select obb --center %.17g,%.17g,%.17g --axes 0,1,0,1,0,0,0,0,1 --extents %.17g,%.17g,%.17g -q %s",
                mid.x(), mid.y(), mid.z(), 2 * half, 2 * half, 2 * half, file.c_str());
  r = run(args);
  EXPECT_EQ(r.output, box);
  EXPECT_EQ(run("select obb --center 0,0,0 --axes 1,0,0,1,0,0,0,0,1 --extents 1,1,1 " + file).status, 2);
}

// A camera 10 m above the origin looking straight down (-z), 90 degree field of view, 100 x 100
// pixels: by hand, (0,0,0) lands on pixel (50, 50) at depth 10, (1,0,0) on (55, 50), (0,1,0) on
// (50, 45), and (0,0,-1) on (50, 50) again, 11 m away: hidden behind the first.
struct ScreenFixture {
  test::TempDir dir;
  std::string cloud = dir.path("four.ply"), camera = dir.path("camera.json");
  ScreenFixture() {
    test::writeBytes(cloud,
                     "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                     "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 -1\n");
    test::writeBytes(camera,
                     "{\"view\": [[1,0,0,0],[0,1,0,0],[0,0,1,-10],[0,0,0,1]],\n"
                     " \"projection\": [[1,0,0,0],[0,1,0,0],[0,0,-1.002002002,-0.2002002002],[0,0,-1,0]],\n"
                     " \"width\": 100, \"height\": 100}\n");
  }
};

TEST(Pcannotate, SelectFrustumLassoAndPointFromACameraFile) {
  const ScreenFixture f;
  const std::string cam = " --camera " + f.camera + " -q " + f.cloud;
  EXPECT_EQ(run("select frustum --rect 48,48,52,52" + cam).output, "0\n");
  EXPECT_EQ(run("select frustum --rect 48,48,52,52 --through" + cam).output, "0\n3\n");
  EXPECT_EQ(run("select frustum --rect 40,40,60,60" + cam).output, "0\n1\n2\n");
  EXPECT_EQ(run("select frustum --rect 40,40,60,60 --depth 10.5,12 --through" + cam).output, "3\n");
  // A quadrilateral around pixel (55, 50) only (its centre 55.5, 50.5 is inside), and a triangle
  // whose slanted edge passes right of that centre (x = 55.92 at y = 50.5), so it misses.
  EXPECT_EQ(run("select lasso --polygon 53,48,58,48,58,52,53,52" + cam).output, "1\n");
  EXPECT_EQ(run("select lasso --polygon 53,47,58,47,58,53" + cam).output, "");
  // A stroke down to (50, 44): point 2's pixel centre (50.5, 45.5) is 1.58 px from its end.
  EXPECT_EQ(run("select brush --path 50,20,50,44 --radius 2" + cam).output, "2\n");
  EXPECT_EQ(run("select brush --path 50,20,50,44 --radius 1" + cam).output, "");
  EXPECT_EQ(run("select point --at 54,51" + cam).output, "1\n");
  EXPECT_EQ(run("select point --at 50,50" + cam).output, "0\n");  // the nearer of the two
  EXPECT_EQ(run("select point --at 90,90" + cam).output, "");
  EXPECT_EQ(run("select frustum --rect 1,2,3" + cam).status, 2);
}

TEST(Pcannotate, SelectRefusesABadCameraFileByName) {
  const ScreenFixture f;
  test::writeBytes(f.camera, "{\"view\": [[1,0,0,0],[0,1,0,0],[0,0,1,-10]], \"width\": 100, \"height\": 100}");
  const auto r = run("select frustum --rect 0,0,10,10 --camera " + f.camera + " " + f.cloud);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find(f.camera), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'view' must be four rows of four numbers"), std::string::npos) << r.output;
}

TEST(Pcannotate, SelectPixelGivesItsPointOrTheInvalidPixel) {
  const auto file = test::testData("valid/ptx_crlf_short_invalid_lines.ptx");
  EXPECT_EQ(run("select pixel --pixel 1,1 " + file).output, "1\n");
  EXPECT_EQ(run("select pixel --pixel 1,0 --json " + file).output, "{\"points\":[],\"invalidPixels\":[[1,0]]}\n");
  EXPECT_EQ(run("select pixel --pixel 3,0 " + file).status, 1);
}

TEST(Pcannotate, SelectCompleteReadsAnIdListAndNamesItsBadLines) {
  test::TempDir dir;
  const std::string sim = dir.path("room");
  ASSERT_EQ(run("simulate -o " + sim + " --scans 2 --rows 120 --cols 240 -q").status, 0);
  const std::string scans = " " + sim + "/scan_0.ptx " + sim + "/scan_1.ptx";
  // A region on the floor below scanner 0, then its completion: only more points.
  const auto region = run("select region --seed 10,120 --threshold 30 -q" + scans);
  ASSERT_EQ(region.status, 0) << region.output;
  test::writeBytes(dir.path("ids.txt"), region.output);
  const auto completed = run("select complete --ids " + dir.path("ids.txt") + " -q" + scans);
  ASSERT_EQ(completed.status, 0) << completed.output;
  EXPECT_GT(completed.output.size(), region.output.size());
  test::writeBytes(dir.path("bad.txt"), "12\n\nseven\n");
  const auto bad = run("select complete --ids " + dir.path("bad.txt") + scans);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find(dir.path("bad.txt") + ":3: 'seven' is not a point id"), std::string::npos) << bad.output;
}

// A script's groups hold what the select command selects, locks hold, and the saved files say so.
TEST(Pcannotate, AnnotateScriptBuildsGroupsFromTheSelectTools) {
  const PacketFixture f;
  const auto region = f.select("region --seed 5,5 --threshold 30");
  const auto sphere = f.select("sphere --center 0,0,0 --radius 1");
  ASSERT_GT(region.size(), 100u);
  ASSERT_GT(sphere.size(), 100u);
  const std::string ops = f.script("ops.txt",
                                   "create floor   # the first group\n"
                                   "select region --seed 5,5 --threshold 30\n"
                                   "add\n"
                                   "label . floor\n"
                                   "create \"a ball\"\n"
                                   "select sphere --center 0,0,0 --radius 1\n"
                                   "add \"a ball\"\n"
                                   "lock \"a ball\"\n"
                                   "select box --min -100,-100,-100 --max 100,100,100\n"
                                   "select subtract sphere --center 0,0,0 --radius 0.5\n"
                                   "add floor\n"
                                   "undo\n"
                                   "redo\n");
  auto r = run("annotate -q " + f.pcf + " --ops " + ops + " --save");
  ASSERT_EQ(r.status, 0) << r.output;
  const core::Labelling l = f.saved();
  ASSERT_EQ(l.groups.size(), 2u);
  EXPECT_EQ(l.groups[0].name, "floor");
  EXPECT_EQ(l.groups[0].label, "floor");
  EXPECT_EQ(l.groups[1].name, "a ball");
  EXPECT_TRUE(l.groups[1].isLocked);
  EXPECT_EQ(membersOf(l, 2), sphere);  // locked: the last add took none of it
  const auto inner = f.select("sphere --center 0,0,0 --radius 0.5");
  std::size_t floor = 0;
  for (std::uint32_t i = 0; i < l.pointGroup.size(); ++i) {
    const bool inSphere = std::binary_search(sphere.begin(), sphere.end(), i);
    const bool inInner = std::binary_search(inner.begin(), inner.end(), i);
    const std::uint32_t want = inSphere ? 2 : (inInner ? core::kNoGroup : 1);
    if (l.pointGroup[i] != want) {
      ADD_FAILURE() << "point " << i << " in " << l.pointGroup[i] << ", expected " << want;
      break;
    }
    floor += want == 1;
  }
  EXPECT_GT(floor, 1000u);
}

// Work not saved stays in the journal: a second script is refused until --recover, which saves
// exactly what --save would have; replay applies a journal copy the same way.
TEST(Pcannotate, UnsavedWorkIsRecoveredFromTheJournal) {
  const PacketFixture f;
  const std::string ops = f.script("ops.txt",
                                   "create\nselect region --seed 5,5 --threshold 25\nadd\nlabel 1 wall\n"
                                   "create\nselect pixel --scan 1 --pixel 3,4\nadd 2\n");
  auto r = run("annotate -q " + f.pcf + " --ops " + ops);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(std::ifstream(f.dir.path("room.glf")).good());  // nothing saved
  const std::string journal = test::readBytes(f.dir.path("room.journal"));
  r = run("annotate -q " + f.pcf + " --ops " + ops);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("unsaved operations"), std::string::npos) << r.output;
  r = run("annotate " + f.pcf + " --recover");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("recovered 5 operations"), std::string::npos) << r.output;
  const core::Labelling recovered = f.saved();
  ASSERT_EQ(recovered.groups.size(), 2u);
  EXPECT_EQ(recovered.groups[0].label, "wall");
  EXPECT_EQ(membersOf(recovered, 1), f.select("region --seed 5,5 --threshold 25"));
  // The same journal replayed onto an empty annotation of a second packet.
  const PacketFixture g;
  test::writeBytes(g.dir.path("copy.journal"), journal);
  r = run("replay " + g.pcf + " " + g.dir.path("copy.journal"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(g.saved() == recovered);
  // A journal cut in its last record: the whole records are replayed, the rest dropped.
  test::writeBytes(g.dir.path("torn.journal"), journal.substr(0, journal.size() - 3));
  const PacketFixture h;
  r = run("replay " + h.pcf + " " + g.dir.path("torn.journal"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("replayed 4 operations; dropped"), std::string::npos) << r.output;
}

// Any input, not only a packet (issue 13): a PTX set annotated, killed before its first save (the
// script ends unsaved), recovered from the journal beside it, and saved as a new packet; the
// same script through a packet selects the same points.
TEST(Pcannotate, APtxAnnotatedAndNeverSavedIsRecoveredAndSavedAsAPacket) {
  const PacketFixture f;
  const std::string ptx = f.dir.path("scan.ptx");
  test::writeBytes(ptx, test::readBytes(PCAN_SAMPLE_PTX));
  const std::string ops = f.script("ops.txt",
                                   "select region --seed 5,5 --threshold 25\nadd new wall\n"
                                   "select add pixel --scan 1 --pixel 3,4\nselect subtract region --seed 5,5 "
                                   "--threshold 25\nadd new\n");
  auto r = run("annotate " + ptx + " --ops " + ops);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("not saved: the changes are in " + ptx + ".journal"), std::string::npos) << r.output;
  r = run("annotate -q " + ptx + " --ops " + ops + " --save");
  EXPECT_EQ(r.status, 2) << "a PTX is not a packet: --save-as";
  EXPECT_NE(r.output.find("--save-as"), std::string::npos) << r.output;
  r = run("annotate " + ptx + " --recover --save-as " + f.dir.path("saved.pcf"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("recovered 2 operations"), std::string::npos) << r.output;
  const core::Labelling l = f.saved("saved");
  ASSERT_EQ(l.groups.size(), 2u);
  EXPECT_EQ(l.groups[0].label, "wall");
  EXPECT_EQ(membersOf(l, 1), f.select("region --seed 5,5 --threshold 25"));
  EXPECT_EQ(membersOf(l, 2).size(), 1u);  // the one pixel's point
  EXPECT_FALSE(std::ifstream(ptx + ".journal").good()) << "the work is in the packet now";
  r = run("annotate " + ptx + " --recover");
  EXPECT_NE(r.output.find("nothing to recover"), std::string::npos) << r.output;
  // --save-as never over an input.
  r = run("annotate -q " + ptx + " --ops " + ops + " --save-as " + ptx);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(test::readBytes(ptx), test::readBytes(PCAN_SAMPLE_PTX));
}

TEST(Pcannotate, AnnotateScriptErrorsNameTheLine) {
  const PacketFixture f;
  auto r = run("annotate -q " + f.pcf + " --ops " + f.script("a.txt", "create\n\nfrobnicate 3\n"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("a.txt:3: unknown operation frobnicate"), std::string::npos) << r.output;
  r = run("annotate -q --discard-journal " + f.pcf + " --ops " + f.script("b.txt", "select sphere --radius 1\n"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("b.txt:1: select: --center is required"), std::string::npos) << r.output;
  r = run("annotate -q --discard-journal " + f.pcf + " --ops " + f.script("c.txt", "create\nselect box --min 0,0,0 --max 1,1,1\nadd 7\n"));
  EXPECT_NE(r.output.find("c.txt:3: annotation: no group 7"), std::string::npos) << r.output;
  EXPECT_EQ(run("annotate " + f.pcf).status, 2);
}

// labels export writes what the saved annotation holds; a script's export line the same before
// saving; stats counts per label.
TEST(Pcannotate, LabelsExportAndStats) {
  const PacketFixture f;
  const std::string ops = f.script("ops.txt",
                                   "create\nselect region --seed 5,5 --threshold 30\nadd\nlabel . floor\n"
                                   "create\nselect sphere --center 0,0,1 --radius 0.6\nadd\n"
                                   "export summary-csv " + f.dir.path("script.csv") + "\nsave\n");
  auto r = run("annotate -q " + f.pcf + " --ops " + ops);
  ASSERT_EQ(r.status, 0) << r.output;
  r = run("labels export " + f.pcf + " --format summary-csv -o " + f.dir.path("cli.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(test::readBytes(f.dir.path("cli.csv")), test::readBytes(f.dir.path("script.csv")));
  const core::Labelling l = f.saved();
  r = run("labels export " + f.pcf + " -o " + f.dir.path("out.ply"));
  ASSERT_EQ(r.status, 0) << r.output;
  auto ply = io::readPly(f.dir.path("out.ply"));
  ASSERT_TRUE(ply.ok()) << ply.error().describe();
  const core::ExtraField* instance = ply.value().cloud.findExtraField("instance");
  ASSERT_NE(instance, nullptr);
  // Each point's scan, row and column, to map labels back to pixels.
  const core::PointCloud& c = ply.value().cloud;
  EXPECT_TRUE(c.hasScanGrid() || (c.findExtraField("scan") && c.findExtraField("row") && c.findExtraField("col")));
  // Labels sort by name: floor is 1, Unlabelled_2 is 2; instances follow the groups.
  for (std::size_t i = 0; i < l.pointGroup.size(); ++i) {
    const double want = l.pointGroup[i] == core::kNoGroup ? 0 : l.pointGroup[i];
    if (instance->values[i] != want) {
      ADD_FAILURE() << "point " << i;
      break;
    }
  }
  EXPECT_NE(test::readBytes(f.dir.path("out.labels.json")).find("\"name\": \"Unlabelled_2\""), std::string::npos);
  r = run("labels export " + f.pcf + " --format kitti -o " + f.dir.path("out.label"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(test::readBytes(f.dir.path("out.label")).size(), 4 * l.pointGroup.size());
  r = run("labels stats " + f.pcf);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("floor"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Unlabelled_2"), std::string::npos) << r.output;
  EXPECT_EQ(run("labels export " + f.pcf + " --format xml -o x").status, 2);
}

// The sample room's floor, ceiling and four walls become groups with their planes; a locked
// group keeps its points; the result is a packet with its annotation.
TEST(Pcannotate, SegmentPlanesWritesGroupsWithPlanes) {
  const PacketFixture f;
  const std::string ops = f.script("lock.txt", "create\nselect sphere --center 0,0,0 --radius 1\nadd\nlock .\nsave\n");
  ASSERT_EQ(run("annotate -q " + f.pcf + " --ops " + ops).status, 0);
  const std::string out = f.dir.path("seg.pcf");
  auto r = run("segment planes -q --json " + f.pcf + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  auto json = io::parseJson(r.output, "stdout");
  ASSERT_TRUE(json.ok()) << r.output;
  ASSERT_GE(json.value().find("planes")->asArray()->size(), 6u) << r.output;
  auto d = io::readPacket(out);
  ASSERT_TRUE(d.ok());
  std::vector<std::uint64_t> pixels;
  for (const auto& m : d.value().maps) pixels.push_back(m.pixelCount());
  auto l = io::readLabelling(f.dir.path("seg.glf"), f.dir.path("seg.slf"), d.value().cloud.pointCount(), pixels);
  ASSERT_TRUE(l.ok()) << l.error().describe();
  std::size_t planes = 0;
  for (const auto& g : l.value().groups) {
    if (g.name.rfind("Plane_", 0) != 0) continue;
    ++planes;
    ASSERT_TRUE(g.primitive);
    EXPECT_EQ(g.primitive->type, core::PrimitiveType::Plane);
    EXPECT_NEAR(std::hypot(g.primitive->parameters[0], g.primitive->parameters[1], g.primitive->parameters[2]), 1.0, 1e-9);
  }
  EXPECT_GE(planes, 6u);
  EXPECT_EQ(membersOf(l.value(), 1), f.select("sphere --center 0,0,0 --radius 1"));  // the locked group
  EXPECT_EQ(run("segment planes -q " + f.pcf + " -o " + f.dir.path("x.ply")).status, 2);
}

// segment fit on a patch of the sample room's floor: a plane recommended, z up; --accept makes
// it a group of the packet's annotation.
TEST(Pcannotate, SegmentFitRecommendsAndAccepts) {
  const PacketFixture f;
  const std::string ids = f.dir.path("patch.txt");
  test::writeBytes(ids, run("select box -q --min -1,-1,-0.1 --max 1,1,0.1 " + f.pcf).output);
  auto r = run("segment fit -q --json " + f.pcf + " --ids " + ids);
  ASSERT_EQ(r.status, 0) << r.output;
  auto json = io::parseJson(r.output, "stdout");
  ASSERT_TRUE(json.ok()) << r.output;
  ASSERT_NE(json.value().find("recommended")->asString(), nullptr) << r.output;
  EXPECT_EQ(*json.value().find("recommended")->asString(), "plane");
  const auto& plane = (*json.value().find("fits")->asArray())[0];
  EXPECT_NEAR(std::abs(*(*plane.find("parameters")->asArray())[2].asNumber()), 1.0, 1e-3);
  EXPECT_EQ(json.value().find("quadric")->find("coefficients")->asArray()->size(), 10u);
  r = run("segment fit -q " + f.pcf + " --ids " + ids + " --accept plane");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("accepted: group 1 (Plane_1)"), std::string::npos) << r.output;
  const core::Labelling l = f.saved();
  ASSERT_EQ(l.groups.size(), 1u);
  ASSERT_TRUE(l.groups[0].primitive);
  EXPECT_EQ(l.groups[0].primitive->type, core::PrimitiveType::Plane);
  EXPECT_EQ(run("segment fit -q " + f.pcf).status, 2);
  EXPECT_EQ(run("segment fit -q " + f.pcf + " --group nobody").status, 1);
}

// render writes a valid PNG of the asked size; decoded (zlib), the planes' colours are in it.
TEST(Pcannotate, RenderWritesAPngOfTheGroups) {
  const PacketFixture f;
  ASSERT_EQ(run("segment planes -q " + f.pcf + " -o " + f.dir.path("seg.pcf")).status, 0);
  auto r = run("render " + f.dir.path("seg.pcf") + " -o " + f.dir.path("seg.png") + " --width 200 --height 120");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string png = test::readBytes(f.dir.path("seg.png"));
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t{static_cast<unsigned char>(png[at])} << 24) | (std::uint32_t{static_cast<unsigned char>(png[at + 1])} << 16) |
           (std::uint32_t{static_cast<unsigned char>(png[at + 2])} << 8) | std::uint32_t{static_cast<unsigned char>(png[at + 3])};
  };
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), 200u);
  EXPECT_EQ(be32(20), 120u);
  const std::size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  const std::uint32_t length = be32(idat - 4);
  std::vector<unsigned char> raw(static_cast<std::size_t>(121 * 200 * 3));
  uLongf rawSize = static_cast<uLongf>(raw.size());
  ASSERT_EQ(::uncompress(raw.data(), &rawSize, reinterpret_cast<const unsigned char*>(png.data() + idat + 4), length), Z_OK);
  ASSERT_EQ(rawSize, 120u * (1 + 200 * 3));
  std::size_t coloured = 0;
  for (std::size_t y = 0; y < 120; ++y) {
    for (std::size_t x = 0; x < 200; ++x) {
      const unsigned char* p = raw.data() + y * 601 + 1 + 3 * x;
      coloured += !(p[0] == 255 && p[1] == 255 && p[2] == 255) && !(p[0] == p[1] && p[1] == p[2]);  // neither background nor grey
    }
  }
  EXPECT_GT(coloured, 2000u);
  EXPECT_EQ(run("render " + f.pcf + " -o x.png --colour heat").status, 2);
}

}  // namespace
}  // namespace pcan::cli

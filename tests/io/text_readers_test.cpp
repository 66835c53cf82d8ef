#include "io/text/text_readers.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/dataset_io.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

core::Dataset xyz(const std::string& text, TextReadOptions o = {}) {
  auto r = readXyzBuffer(text.data(), text.size(), "t.xyz", o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
  return r.ok() ? std::move(r.value()) : core::Dataset{};
}

core::Dataset pts(const std::string& text, TextReadOptions o = {}) {
  auto r = readPtsBuffer(text.data(), text.size(), "t.pts", o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
  return r.ok() ? std::move(r.value()) : core::Dataset{};
}

std::string xyzRefusal(const std::string& text, TextReadOptions o = {}) {
  auto r = readXyzBuffer(text.data(), text.size(), "t.xyz", o);
  return r.ok() ? "read" : r.error().describe();
}

std::string ptsRefusal(const std::string& text, TextReadOptions o = {}) {
  auto r = readPtsBuffer(text.data(), text.size(), "t.pts", o);
  return r.ok() ? "read" : r.error().describe();
}

std::string properties(const core::PointCloud& c) {
  std::string p = "x y z";
  if (c.hasNormals()) p += " nx ny nz";
  if (c.hasColours()) p += " rgb";
  if (c.hasAlpha()) p += " a";
  if (c.hasIntensity()) p += " i";
  for (const auto& f : c.extraFields) p += " " + f.name;
  return p;
}

TEST(XyzReader, GuessesTheColumnsFromTheValues) {
  EXPECT_EQ(properties(xyz("1 2 3\n4 5 6\n").cloud), "x y z");
  EXPECT_EQ(properties(xyz("1 2 3 0.5\n").cloud), "x y z i");
  EXPECT_EQ(properties(xyz("1 2 3 0 0 1\n4 5 6 0.6 0.8 0\n").cloud), "x y z nx ny nz");
  EXPECT_EQ(properties(xyz("1 2 3 10 20 30\n").cloud), "x y z rgb");
  // Seven: the last column constant is CloudCompare's alpha; otherwise intensity first.
  EXPECT_EQ(properties(xyz("1 2 3 10 20 30 255\n1 2 3 40 50 60 255\n").cloud), "x y z rgb a");
  EXPECT_EQ(properties(xyz("1 2 3 -1035 20 30 40\n1 2 3 -900 50 60 70\n").cloud), "x y z rgb i");
  EXPECT_EQ(properties(xyz("1 2 3 10 20 30 0 0 1\n").cloud), "x y z nx ny nz rgb");
  EXPECT_EQ(properties(xyz("1 2 3 7 8\n").cloud), "x y z column_4 column_5");
  const auto d = xyz("1 2 3 10 20 30 0 0 1\n");
  EXPECT_EQ(d.cloud.colours[0], (core::Rgb8{10, 20, 30}));
  EXPECT_EQ(d.cloud.normals[0].z, 1.0f);
  EXPECT_EQ(d.notes.front(), "columns x,y,z,r,g,b,nx,ny,nz (guessed from the values; --columns to override)");
}

TEST(XyzReader, ReadsHeadersSeparatorsAndFarCoordinates) {
  const auto csv =
      xyz("X,Y,Z,Intensity,Class\n665187.522077, 5648349.895035,241.767693,12,2\n665180.5,5648347.25,241.5,3,6\n");
  ASSERT_EQ(csv.cloud.pointCount(), 2u);
  EXPECT_EQ(csv.cloud.origin, Eigen::Vector3d(665188, 5648350, 242));
  EXPECT_NEAR(csv.cloud.globalPosition(0).x(), 665187.522077, 1e-4);
  EXPECT_EQ(csv.cloud.globalPosition(1), Eigen::Vector3d(665180.5, 5648347.25, 241.5));
  EXPECT_EQ(csv.cloud.intensity[1], 3.0f);
  ASSERT_EQ(csv.cloud.extraFields.size(), 1u);
  EXPECT_EQ(csv.cloud.extraFields[0].name, "Class");
  EXPECT_EQ(csv.cloud.extraFields[0].values[1], 6);
  EXPECT_EQ(csv.sourceFormat, "text, comma separated");
  // CloudCompare's commented header names the columns; semicolons; fractions of colour scaled.
  const auto cc = xyz("// written by CloudCompare\n//X;Y;Z;R;G;B\n1;2;3;0.5;0.25;1\n");
  EXPECT_EQ(cc.cloud.colours[0], (core::Rgb8{128, 64, 255}));
  EXPECT_EQ(cc.notes.front(), "columns x,y,z,r,g,b (named by the header)");
  const auto wide = xyz("1 2 3 65535 32768 0\n");
  EXPECT_EQ(wide.cloud.colours[0], (core::Rgb8{255, 128, 0}));
}

TEST(XyzReader, TakesTheColumnsItIsGiven) {
  TextReadOptions o;
  o.columns = "skip,z,y,x,label";
  const auto d = xyz("9 1 2 3 4\n", o);
  EXPECT_EQ(d.cloud.globalPosition(0), Eigen::Vector3d(3, 2, 1));
  EXPECT_EQ(properties(d.cloud), "x y z label");
  o.columns = "x,y,z,r,g,b";
  EXPECT_EQ(xyzRefusal("1 2 3 4\n", o), "t.xyz:1: --columns names 6 columns (x,y,z,r,g,b), the line has 4 values");
  o.columns = "x,y,r,g,b";
  EXPECT_EQ(xyzRefusal("1 2 3 4 5\n", o), "--columns must name x, y and z (it names x,y,r,g,b)");
  o.columns = "x,y,z,nx";
  EXPECT_EQ(xyzRefusal("1 2 3 4\n", o), "--columns names only part of nx, ny, nz");
}

TEST(XyzReader, RefusesLinesThatDoNotFitNamingThemOrDropsThem) {
  const std::string text = "1 2 3\n\n4 5 6\n7 8\n9 x 1\n10 11 nan\n12 13 14\n";
  EXPECT_EQ(xyzRefusal(text), "t.xyz:4: 2 values where the columns (x,y,z) need 3 (--drop-invalid drops such lines)");
  EXPECT_EQ(xyzRefusal("1 2 3\n9 x 1\n"), "t.xyz:2: 'x' is not a number (column 2, y)");
  EXPECT_EQ(xyzRefusal("1 2 3\n9 1 inf\n"),
            "t.xyz:2: 'inf' in column 3 (z) is not finite (--drop-invalid drops such lines)");
  TextReadOptions drop;
  drop.dropInvalid = true;
  const auto d = xyz(text, drop);
  ASSERT_EQ(d.cloud.pointCount(), 3u);
  EXPECT_EQ(d.cloud.globalPosition(2), Eigen::Vector3d(12, 13, 14));
  EXPECT_EQ(d.notes.back(), "dropped 3 lines that did not fit the columns");
  EXPECT_EQ(xyzRefusal("# only a comment\n\n"), "t.xyz: no point: the file holds no data line");
}

// Enough lines that both cores parse a part each: the line named and the points kept must not
// depend on where the parts meet.
TEST(XyzReader, ReadsAndRefusesLargeFilesAcrossTheirParts) {
  std::ostringstream text;
  for (int i = 0; i < 60000; ++i) text << i << " " << i * 0.5 << " -" << i << "\n";
  std::string s = text.str();
  const auto d = xyz(s);
  ASSERT_EQ(d.cloud.pointCount(), 60000u);
  EXPECT_EQ(d.cloud.globalPosition(45678), Eigen::Vector3d(45678, 22839, -45678));
  s += "1 2\n";
  for (int i = 0; i < 100; ++i) s += "1 2 3\n";
  EXPECT_EQ(xyzRefusal(s), "t.xyz:60001: 2 values where the columns (x,y,z) need 3 (--drop-invalid drops such lines)");
  TextReadOptions drop;
  drop.dropInvalid = true;
  EXPECT_EQ(xyz(s, drop).cloud.pointCount(), 60100u);
}

TEST(PtsReader, ReadsBlocksWithIntensityAsWritten) {
  const auto d = pts("2\n1 2 3 -1035 97 59 38\n4 5 6 2047 0 0 255\n\n1\n7 8 9 -2048 1 2 3\n");
  ASSERT_EQ(d.cloud.pointCount(), 3u);
  EXPECT_EQ(d.cloud.intensity[0], -1035.0f);
  EXPECT_EQ(d.cloud.intensity[2], -2048.0f);
  EXPECT_EQ(d.cloud.colours[1], (core::Rgb8{0, 0, 255}));
  EXPECT_EQ(d.cloud.globalPosition(2), Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(d.notes.front(), "2 blocks, read as one cloud");
  EXPECT_EQ(d.sourceFormat, "pts");
  EXPECT_EQ(pts("1 2 3\n4 5 6\n").cloud.pointCount(), 2u);  // no count line: all points
}

TEST(PtsReader, RefusesCountsAndLayoutsThatDisagree) {
  EXPECT_EQ(ptsRefusal("3\n1 2 3\n4 5 6\n"), "t.pts:1: the block's count line promises 3 points, 2 lines follow");
  EXPECT_EQ(ptsRefusal("1\n1 2 3\n1\n1 2 3 4\n"), "t.pts:4: this block's lines have 4 values, the first block's 3");
  EXPECT_EQ(
      ptsRefusal("1\n1 2 3 4 5\n"),
      "t.pts:2: 5 values: a PTS line holds x y z, x y z i, x y z r g b or x y z i r g b (--columns names others)");
  EXPECT_EQ(ptsRefusal("2\n1 2 3\n1 2\n"),
            "t.pts:3: 2 values where the columns (x,y,z) need 3 (--drop-invalid drops such lines)");
  EXPECT_EQ(ptsRefusal("two\n1 2 3\n"), "t.pts:1: 'two' is not a point count");
}

TEST(TextReaders, AreReadThroughTheDatasetLoader) {
  for (const char* name : {"a.xyz", "a.TXT", "a.csv", "a.asc"})
    EXPECT_EQ(formatFromPath(name).value(), FileFormat::Xyz);
  EXPECT_EQ(formatFromPath("a.pts").value(), FileFormat::Pts);
}

// Each value checked against the file's own text, split here with strtod.
TEST(TextRealData, ValuesAgreeWithTheText) {
  PCAN_REQUIRE_SHARED_DATA();
  struct File {
    const char* path;
    std::size_t skipLines, points;
  };
  for (const File& f :
       {File{"pts/pdal-tls-xyz-intensity-rgb.pts", 1, 19}, File{"pts/pdal-xyz-intensity-only.pts", 1, 8},
        File{"xyz/trimesh-agisoft-xyzrgb-int.xyz", 0, 100},
        File{"xyz/trimesh-cloudcompare-xyzrgba-float.xyz", 0, 101}}) {
    const std::string path = test::sharedData(f.path);
    auto d = readDataset({path});
    ASSERT_TRUE(d.ok()) << d.error().describe();
    const core::PointCloud& c = d.value().cloud;
    ASSERT_EQ(c.pointCount(), f.points) << f.path;
    std::ifstream in(path);
    std::string line;
    for (std::size_t k = 0; k < f.skipLines; ++k) std::getline(in, line);
    for (std::size_t i = 0; i < f.points; ++i) {
      ASSERT_TRUE(std::getline(in, line));
      std::istringstream words(line);
      std::vector<double> v;
      for (std::string w; words >> w;) v.push_back(std::strtod(w.c_str(), nullptr));
      const Eigen::Vector3d p = c.globalPosition(i);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(p[a], v[static_cast<std::size_t>(a)], 1e-4) << f.path << " point " << i;
      const bool intensity = c.hasIntensity();
      if (intensity) {
        EXPECT_EQ(c.intensity[i], static_cast<float>(v[3])) << f.path;
      }
      if (c.hasColours()) {
        const std::size_t at = intensity ? 4 : 3;
        EXPECT_EQ(c.colours[i], (core::Rgb8{static_cast<std::uint8_t>(v[at]), static_cast<std::uint8_t>(v[at + 1]),
                                            static_cast<std::uint8_t>(v[at + 2])}))
            << f.path << " point " << i;
      }
      if (c.hasAlpha()) {
        EXPECT_EQ(c.alpha[i], static_cast<std::uint8_t>(v[6]));
      }
    }
  }
}

}  // namespace
}  // namespace pcan::io

// What pcannotate says when a user gets something wrong: the right file named once, what the
// command needs, numbers checked with readable ranges, and nothing written silently wrong.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli/cli_support.h"
#include "support/test_support.h"

namespace pcan::cli {
namespace {

bool has(const RunResult& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

TEST(Messages, LoadingTwoFilesThatAreNotPtxNamesTheOneAtFault) {
  test::TempDir dir;
  const std::string a = test::testData("valid/ply_ascii_crlf.ply"), b = test::testData("valid/ply_ascii_float_colours.ply");
  const auto r = run("convert " + a + " " + b + " -o " + dir.path("m.ply"));
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "pcannotate: " + a + ": only PTX files can be loaded together into one dataset, and this one of "
                      "the 2 inputs is not PTX\n");
}

TEST(Messages, ACommandThatNeedsAPacketSaysSoInsteadOfSwappingTheExtension) {
  test::TempDir dir;
  const std::string ply = test::testData("valid/ply_ascii_crlf.ply");
  for (const std::string& args : {"labels stats " + ply, "segment fit " + ply + " --group 1"}) {
    const auto r = run(args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_TRUE(has(r, ply + ": this needs a packet's .pcf")) << args << "\n" << r.output;
    EXPECT_FALSE(has(r, ".pcf: cannot open")) << r.output;
  }
}

TEST(Messages, NumbersAreCheckedWithReadableRanges) {
  const std::string in = " " + std::string(PCAN_SAMPLE_PTX);
  struct Case {
    std::string args, says;
  };
  for (const Case& c : std::vector<Case>{
           {"select sphere --center 0,0,0 --radius 0" + in, "--radius: 0 is not above 0"},
           {"select sphere --center 0,0,0 --radius nan" + in, "--radius: 'nan' is not a finite number"},
           {"select region --seed 1,1 --threshold -3" + in, "--threshold: -3 is not at least 0"},
           {"select region --seed 1,1 --threshold inf" + in, "--threshold: 'inf' is not a finite number"},
           {"simulate -o x --seed -1", "--seed: '-1' is not a whole number"},
           {"simulate -o x --seed 99999999999999999999", "is not a whole number from 0 to 18446744073709551615"},
           {"render" + in + " -o x.png --max-z nan", "--max-z: 'nan' is not a finite number"},
           {"segment planes" + in + " -o x.pcf --normal-deg 91", "--normal-deg: 91 is not from 0 to 90"},
       }) {
    const auto r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(has(r, c.says)) << c.args << "\n" << r.output;
    EXPECT_FALSE(has(r, "1.79769")) << r.output;  // no DBL_MAX, in any spelling
    EXPECT_FALSE(has(r, "308")) << r.output;
  }
}

TEST(Messages, AGroupIdTheGlfDoesNotDefineIsBlamedOnTheGlf) {
  const PacketFixture f;
  ASSERT_EQ(run("annotate -q " + f.pcf + " --ops " + f.script("ops.txt", "create\nselect box --min -9,-9,-9 --max 9,9,9\nadd\n") +
                " --save")
                .status,
            0);
  std::string glf = test::readBytes(f.dir.path("room.glf"));
  const std::size_t last = glf.size() - 4;
  glf[last] = '\x2a';  // the last point's group id: 42, defined nowhere
  test::writeBytes(f.dir.path("room.glf"), glf);
  const auto r = run("labels stats " + f.pcf);
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r, f.dir.path("room.glf") + "@byte " + std::to_string(last) + ": point ")) << r.output;
  EXPECT_TRUE(has(r, "is in group 42, which the file does not define")) << r.output;
}

TEST(Messages, AFileThatIsNoJournalIsCalledSo) {
  const PacketFixture f;
  const auto r = run("replay " + f.pcf + " " + f.pcf);
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r, "not a journal file")) << r.output;
  EXPECT_FALSE(has(r, "not a RNL")) << r.output;
}

TEST(Messages, RenderDrawsASinglePointAndRefusesAnEmptyPicture) {
  test::TempDir dir;
  test::writeBytes(dir.path("one.ply"),
                   "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                   "end_header\n1 2 3\n");
  auto r = run("render " + dir.path("one.ply") + " -o " + dir.path("one.png"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path("one.png")));
  r = run("render " + std::string(PCAN_SAMPLE_PTX) + " -o " + dir.path("none.png") + " --max-z -5");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r, "nothing to draw")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path("none.png")));
}

}  // namespace
}  // namespace pcan::cli

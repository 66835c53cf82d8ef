// The annotate script's language (docs/annotate.md) as a user sees it: the real pcannotate run on
// the sample scan's packet, its messages and what it saved.
#include <gtest/gtest.h>

#include <optional>

#include "cli/cli_support.h"
#include "support/test_support.h"

namespace pcan::cli {
namespace {

bool has(const RunResult& r, const std::string& text) {
  return r.output.find(text) != std::string::npos;
}

// The sample scan as a packet; scripts run on it and what they saved.
struct ScriptFixture {
  test::TempDir dir;
  std::string pcf = dir.path("room.pcf");
  std::size_t pointCount = 0;
  std::vector<std::uint64_t> pixelCounts;
  ScriptFixture() {
    const auto r = run("convert -q " + std::string(PCAN_SAMPLE_PTX) + " -o " + pcf);
    EXPECT_EQ(r.status, 0) << r.output;
    auto d = io::readPacket(pcf);
    EXPECT_TRUE(d.ok());
    if (!d.ok()) return;
    pointCount = d.value().cloud.pointCount();
    for (const auto& m : d.value().maps) pixelCounts.push_back(m.pixelCount());
  }
  // Runs `text` as a script (a fresh journal each time); `flags` such as "-q --save".
  RunResult script(const std::string& text, const std::string& flags = "-q --save") const {
    test::writeBytes(dir.path("ops.txt"), text);
    return run("annotate --discard-journal " + flags + " " + pcf + " --ops " + dir.path("ops.txt"));
  }
  core::Labelling saved() const {
    auto l = io::readLabelling(dir.path("room.glf"), dir.path("room.slf"), pointCount, pixelCounts);
    EXPECT_TRUE(l.ok()) << l.error().describe();
    return l.ok() ? l.value() : core::Labelling{};
  }
  std::optional<core::GroupRecord> savedGroup(const std::string& name) const {
    for (const auto& g : saved().groups) {
      if (g.name == name) return g;
    }
    return std::nullopt;
  }
};

const std::string kScript = "ops.txt";

TEST(AnnotateScript, RecolourSetsTheColourAndRefusesOutOfRangeValues) {
  const ScriptFixture f;
  auto r = f.script("create wall\nrecolour wall 10,20,255\n");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto wall = f.savedGroup("wall");
  ASSERT_TRUE(wall);
  EXPECT_EQ(wall->colour, (core::Rgb8{10, 20, 255}));
  for (const std::string bad : {"256,0,0", "-1,0,0", "1e308,0,0", "nan,0,0", "1.5,0,0", "1,2"}) {
    r = f.script("create\nrecolour . " + bad + "\n");
    EXPECT_EQ(r.status, 1);
    EXPECT_TRUE(
        has(r, kScript + ":2: recolour: expected R,G,B, three whole numbers from 0 to 255, found '" + bad + "'"))
        << r.output;
  }
}

TEST(AnnotateScript, UndoOfMoreStepsThanThereAreUndoesThemAllAndSaysSo) {
  const ScriptFixture f;
  auto r = f.script("create a\ncreate b\nundo 5\ncreate c\nredo 3\n", "--save");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r, "undid 2 steps of the 5 asked (nothing more to undo): create b; create a")) << r.output;
  EXPECT_TRUE(has(r, "nothing to redo")) << r.output;  // the new step ended the redo branch
  const core::Labelling l = f.saved();
  ASSERT_EQ(l.groups.size(), 1u);
  EXPECT_EQ(l.groups[0].name, "c");
  // Counts that are not whole numbers from 1 to 1000000 are refused, by their text.
  for (const std::string bad : {"0", "-3", "99999999999999999999999", "2.5", "nan", "1e3"}) {
    r = f.script("create\nundo " + bad + "\n");
    EXPECT_EQ(r.status, 1);
    EXPECT_TRUE(has(r, kScript + ":2: undo N: expected a whole number from 1 to 1000000, found '" + bad + "'"))
        << r.output;
  }
}

// Every line prints what it did: one line of output per operation, naming what changed.
TEST(AnnotateScript, EveryLinePrintsWhatItDid) {
  const ScriptFixture f;
  const std::string ops =
      "create floor\nlabel floor ground\nunlabel floor\nrecolour floor 1,2,3\nlock floor\nunlock floor\n"
      "hide floor\nshow floor\nselect-group floor\ndeselect-group floor\nprimitive floor plane 0,0,2,-4\n"
      "primitive floor none\nrename floor ground\ncreate\ndelete 2\n";
  auto r = f.script(ops, "--save");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<std::string> expected{
      "created group 1 (floor)",
      "labelled group 1 (floor) as ground",
      "unlabelled group 1 (floor)",
      "recoloured group 1 (floor) to 1,2,3",
      "locked group 1 (floor)",
      "unlocked group 1 (floor)",
      "hid group 1 (floor)",
      "showed group 1 (floor)",
      "selected in the group list: group 1 (floor)",
      "deselected in the group list: group 1 (floor)",
      "gave group 1 (floor) the plane 0,0,1,-2",
      "removed the primitive of group 1 (floor)",
      "renamed group 1 (floor) to ground",
      "created group 2 (Group_2)",
      "deleted group 2 (Group_2)",
  };
  std::istringstream out(r.output);
  std::vector<std::string> lines;
  for (std::string line; std::getline(out, line);) lines.push_back(line);
  ASSERT_GE(lines.size(), expected.size()) << r.output;
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(lines[i], expected[i]) << "line " << i + 1;
}

TEST(AnnotateScript, UnionOfUnlabelledGroupsIsNamedAndSaysWhatItMade) {
  const ScriptFixture f;
  auto r = f.script("create a\nselect sphere --center 0,0,0 --radius 0.5\nadd\ncreate b\nunion a b\n", "--save");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r, "united groups 1 (a), 2 (b) into group 3 (Group_3), unlabelled\n")) << r.output;
  const core::Labelling l = f.saved();
  ASSERT_EQ(l.groups.size(), 1u);
  EXPECT_EQ(l.groups[0].name, "Group_3");
  r = f.script("create c\nlabel c chair\ncreate d\nlabel d table\nunion c d\n", "");
  EXPECT_TRUE(has(r, "into group 6 (Group_6), labelled chair + table\n")) << r.output;
}

TEST(AnnotateScript, UnterminatedQuoteIsRefusedWithItsLine) {
  const ScriptFixture f;
  const auto r = f.script("create fine\ncreate \"unterminated\n");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r, kScript + ":2: expected a closing '\"', found the end of the line")) << r.output;
}

// A bare number is an id; the same in quotes is a name, so a group named 42 (or "all") is reachable.
TEST(AnnotateScript, QuotedNumbersAndKeywordsNameGroups) {
  const ScriptFixture f;
  auto r = f.script("create 42\ncreate all\nlabel \"42\" answer\nlabel \"all\" everything\nlabel 2 second\n");
  ASSERT_EQ(r.status, 0) << r.output;
  const core::Labelling l = f.saved();
  ASSERT_EQ(l.groups.size(), 2u);
  EXPECT_EQ(l.groups[0].name, "42");
  EXPECT_EQ(l.groups[0].label, "answer");
  EXPECT_EQ(l.groups[1].name, "all");
  EXPECT_EQ(l.groups[1].label, "second");  // the id, after the name
  r = f.script("label 42 x\n");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r, kScript + ":1: no group 42; group 1 (42) is named 42: write \"42\" in quotes to mean a name"))
      << r.output;
}

TEST(AnnotateScript, DuplicateNamesAreRefusedAndAmbiguousNamesNamed) {
  const ScriptFixture f;
  auto r = f.script("create a\ncreate a\n");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r, kScript + ":2: create: the name a is taken by group 1")) << r.output;
  r = f.script("create a\ncreate b\nrename b a\n");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r, kScript + ":3: rename: the name a is taken by group 1")) << r.output;
  r = f.script("create a\nrename a a\ncreate Group_3\ncreate\n");  // the default name is taken too
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r, kScript + ":4: create: the name Group_3 is taken by group 2")) << r.output;
  // An annotation saved elsewhere with two groups of one name: the name is refused, the ids work.
  core::Labelling twins;
  twins.pointGroup.assign(f.pointCount, core::kNoGroup);
  twins.groups.resize(2);
  twins.groups[0].id = 1;
  twins.groups[1].id = 2;
  twins.groups[0].name = twins.groups[1].name = "twin";
  ASSERT_TRUE(io::writeLabelling(f.dir.path("room.glf"), f.dir.path("room.slf"), twins).ok());
  r = f.script("label twin x\n");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r, kScript + ":1: 2 groups are named twin (groups 1 (twin), 2 (twin)); name one by its id"))
      << r.output;
  r = f.script("label 2 x\n");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(f.saved().groups[1].label, "x");
}

// A primitive's numbers are checked against their type's rules, messages quoting what was typed.
TEST(AnnotateScript, PrimitiveParametersAreChecked) {
  const ScriptFixture f;
  const std::vector<std::pair<std::string, std::string>> bad{
      {"sphere 1,2,3,-1", "a sphere's radius must be positive, found -1"},
      {"sphere 1,2,3,0", "a sphere's radius must be positive, found 0"},
      {"sphere 1e308,2,3,1", "a primitive's parameters are from -1e9 to 1e9 (metres, radians), found 1e308"},
      {"sphere nan,2,3,1", "a sphere takes 4 finite numbers separated by commas (c.x,c.y,c.z,r), found 'nan,2,3,1'"},
      {"sphere 1,2,3", "a sphere takes 4 finite numbers separated by commas (c.x,c.y,c.z,r), found '1,2,3'"},
      {"plane 0,0,0,1", "a plane's normal cannot be zero (length at least 1e-9)"},
      {"cylinder 0,0,0,0,0,1,-2", "a cylinder's radius must be positive, found -2"},
      {"cone 0,0,0,0,0,1,2", "a cone's half angle is in radians, above 0 and below pi/2 (1.5708), found 2"},
      {"torus 0,0,0,0,0,1,0.1,-1", "a torus's major radius must be positive, found -1"},
      {"cube 1,2,3", "unknown primitive type 'cube'; known types: plane, sphere, cylinder, cone, torus (or none)"},
  };
  for (const auto& [primitive, message] : bad) {
    const auto r = f.script("create\nprimitive . " + primitive + "\n");
    EXPECT_EQ(r.status, 1);
    EXPECT_TRUE(has(r, kScript + ":2: " + message)) << primitive << ": " << r.output;
  }
  // Axes and normals are scaled to unit length; the plane stays where it was (z = 2).
  const auto r = f.script("create p\nprimitive p plane 0,0,-4,8\ncreate c\nprimitive c cylinder 1,2,3,0,3,4,0.5\n");
  ASSERT_EQ(r.status, 0) << r.output;
  const core::Labelling l = f.saved();
  ASSERT_EQ(l.groups.size(), 2u);
  ASSERT_TRUE(l.groups[0].primitive && l.groups[1].primitive);
  const std::array<double, 4> plane{0, 0, -1, 2};
  for (std::size_t i = 0; i < plane.size(); ++i) EXPECT_DOUBLE_EQ(l.groups[0].primitive->parameters[i], plane[i]);
  const std::array<double, 7> cylinder{1, 2, 3, 0, 0.6, 0.8, 0.5};
  for (std::size_t i = 0; i < cylinder.size(); ++i) EXPECT_DOUBLE_EQ(l.groups[1].primitive->parameters[i], cylinder[i]);
}

}  // namespace
}  // namespace pcan::cli

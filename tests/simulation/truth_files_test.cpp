#include "simulation/truth_files.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "simulation/room_scene.h"
#include "support/test_support.h"

namespace pcan::simulation {
namespace {

TEST(TruthFiles, TruthJsonReadsBackWhatWasWritten) {
  const Scene scene = makeFurnishedRoom(11);
  const auto poses = furnishedRoomScanners(2, 11);
  ScanSettings settings;
  settings.seed = 11;
  std::vector<TruthScan> files(2);
  files[0].ptxFile = files[1].ptxFile = "a.ptx";
  files[1].scanInFile = 1;
  files[0].truthFile = "scan_0.truth";
  files[1].truthFile = "scan_1.truth";
  const Truth truth = describeTruth(scene, poses, settings, files);
  test::TempDir dir;
  ASSERT_TRUE(writeTruthJson(dir.path("truth.json"), truth).ok());
  auto back = readTruthJson(dir.path("truth.json"));
  ASSERT_TRUE(back.ok()) << back.error().describe();
  const Truth& t = back.value();
  EXPECT_EQ(t.seed, 11u);
  EXPECT_EQ(t.rangeNoiseM, 0.003);
  ASSERT_EQ(t.scans.size(), 2u);
  EXPECT_EQ(t.scans[1].scanInFile, 1u);
  EXPECT_EQ(t.scans[1].position, poses[1].position);
  EXPECT_EQ(t.scans[1].yaw, poses[1].yaw);
  EXPECT_EQ(t.scans[0].rows, 1000u);
  ASSERT_EQ(t.instances.size(), scene.surfaces().size());
  std::set<std::string> types;
  for (std::size_t i = 0; i < t.instances.size(); ++i) {
    EXPECT_EQ(t.instances[i].instance, scene.surfaces()[i].instanceId);
    EXPECT_EQ(t.instances[i].className, scene.surfaces()[i].className);
    EXPECT_EQ(t.instances[i].primitive, primitiveOf(scene.surfaces()[i].shape));  // bit-exact doubles
    types.insert(std::string(core::primitiveTypeName(t.instances[i].primitive.type)));
  }
  EXPECT_EQ(types.size(), 5u);  // all five primitive types are in the room
  EXPECT_EQ(t.find(3)->className, "wall");
  EXPECT_EQ(t.find(100000), nullptr);
}

TEST(TruthFiles, BadTruthFilesAreNamed) {
  test::TempDir dir;
  {
    std::ofstream(dir.path("other.json")) << R"({"format": "something else", "version": 1})";
    std::ofstream(dir.path("broken.json")) << R"({"format": "pcannotate-simulation-truth", "version": 1, "seed": 1,
      "rangeNoiseM": 0.003, "scans": [], "instances": [{"instance": 1, "class": "x", "object": "x",
      "primitive": "hexagon", "parameters": [], "bounds": [0,0,0,1,1,1]}]})";
  }
  EXPECT_EQ(readTruthJson(dir.path("other.json")).error().describe(),
            dir.path("other.json") + ": not a simulation truth file");
  EXPECT_EQ(readTruthJson(dir.path("broken.json")).error().describe(),
            dir.path("broken.json") + ": unknown primitive \"hexagon\"");
  core::Array<std::uint32_t> ids(10, 7u);
  ASSERT_TRUE(writePixelTruth(dir.path("s.truth"), ids).ok());
  auto back = readPixelTruth(dir.path("s.truth"), 10);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value(), ids);
  EXPECT_EQ(readPixelTruth(dir.path("s.truth"), 11).error().describe(),
            dir.path("s.truth") + ": holds 40 bytes, expected 11 uint32 pixel ids (44 bytes)");
}

}  // namespace
}  // namespace pcan::simulation

// Nothing a user has is lost by a command: an output that names an input (or a file of its packet)
// or carries another format's extension is refused before any work, a folder that cannot be
// written is found at once, Ctrl-C leaves no temporary and no mixed set of files, and detection and
// fitting leave labelled work where it is.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "cli/cli_support.h"
#include "io/common/json_value.h"
#include "support/test_support.h"

namespace pcan::cli {
namespace {

namespace fs = std::filesystem;

// Every file of a folder with the size and hash of its bytes.
std::map<std::string, std::pair<std::size_t, std::size_t>> snapshot(const std::string& folder) {
  std::map<std::string, std::pair<std::size_t, std::size_t>> files;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string bytes = test::readBytes(e.path().string());
    files[e.path().filename().string()] = {bytes.size(), std::hash<std::string>{}(bytes)};
  }
  return files;
}

TEST(OutputSafety, RefusesAnOutputThatIsAnInputOrAFileOfItsPacket) {
  const PacketFixture f;
  const std::string ptx = f.dir.path("scan_0.ptx");
  fs::copy_file(PCAN_SAMPLE_PTX, ptx);
  fs::copy_file(PCAN_SAMPLE_PTX, f.dir.path("scan_1.ptx"));
  ASSERT_EQ(run("annotate -q " + f.pcf + " --ops " + f.script("ops.txt", "create\nlabel . floor\n") + " --save").status, 0);
  const std::string dir = f.dir.root().string() + "/";
  ASSERT_EQ(run("convert -q " + ptx + " -o " + dir + "in.ply").status, 0);
  const std::string sameFolder = dir + "../" + f.dir.root().filename().string() + "/";
  const auto before = snapshot(f.dir.root().string());
  for (const std::string& args : {
           "ptx2ply -q " + ptx + " " + dir + "scan_1.ptx",  // the output forgotten: scan_0.ptx is no PLY
           "normals -q " + ptx + " -o " + dir + "./scan_0.ptx",
           "normals -q " + dir + "in.ply -o " + sameFolder + "in.ply",  // the same file, spelled otherwise
           "convert -q " + f.pcf + " -o " + dir + "./room.pcf",
           "labels export " + f.pcf + " --format summary-csv -o " + f.pcf,
           "labels export " + f.pcf + " --format kitti -o " + dir + "room.glf",
           "labels export " + f.pcf + " --format summary-json -o " + dir + "room_map0.pmf",
           "render " + f.pcf + " -o " + f.pcf,
           "convert -q " + ptx + " -o " + f.pcf,  // a new packet over the annotated one's geometry
           "convert -q " + f.pcf + " --to ply -o " + dir + "room.journal",
       }) {
    const auto r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("refusing to write"), std::string::npos) << args << "\n" << r.output;
  }
  EXPECT_EQ(snapshot(f.dir.root().string()), before);
}

TEST(OutputSafety, RefusesAnExtensionNamingAnotherFormat) {
  const PacketFixture f;
  const std::string dir = f.dir.root().string() + "/";
  const auto r = run("ptx2ply -q " + dir + "out.ptx " + PCAN_SAMPLE_PTX);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("its extension names PTX but this writes PLY (use .ply)"), std::string::npos) << r.output;
  EXPECT_EQ(run("render " + f.pcf + " -o " + dir + "snap.ply").status, 2);
  EXPECT_EQ(run("labels export " + f.pcf + " --format kitti -o " + dir + "labels.csv").status, 2);
  EXPECT_EQ(run("convert -q " + f.pcf + " --to ply -o " + dir + "x.pcf").status, 2);
  EXPECT_FALSE(fs::exists(dir + "out.ptx"));
  // What is right still works, and an unknown extension with --to is the user's choice.
  EXPECT_EQ(run("labels export " + f.pcf + " --format kitti -o " + dir + "labels.label").status, 0);
  EXPECT_EQ(run("convert -q " + f.pcf + " --to ply -o " + dir + "x.cloud").status, 0);
}

TEST(OutputSafety, AnUnwritableOutputFailsBeforeAnyWork) {
  const PacketFixture f;
  const auto r = run("segment planes -q " + f.pcf + " -o " + f.dir.path("missing/x.pcf"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("cannot write " + f.dir.path("missing/x.pcf") + ": no folder"), std::string::npos) << r.output;
  EXPECT_EQ(run("normals -q " + f.pcf + " -o " + f.dir.root().string()).status, 2);  // a folder

}

// SIGINT at many moments of a simulation that replaces an earlier one: never a temporary left,
// and the folder holds either the earlier set whole or the new one whole.
TEST(OutputSafety, InterruptedSimulationLeavesNoTemporaryAndNoMixedSet) {
  test::TempDir dir;
  const std::string out = dir.path("sim"), reference = dir.path("reference");
  const std::string args = " --seed 5 --scans 3 --rows 150 --cols 300 -q";
  ASSERT_EQ(run("simulate -o " + out + " --seed 4 --scans 3 --rows 120 --cols 240 -q").status, 0);
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(run("simulate -o " + reference + args).status, 0);
  // Interrupts spread over the time a whole run takes here, so they land in every phase.
  const auto whole = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - started);
  const auto older = snapshot(out), newer = snapshot(reference);
  ASSERT_NE(older, newer);
  int interrupted = 0;
  for (int step = 1; step <= 14; ++step) {
    const auto delayMs = whole.count() * step / 14;
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::execl(PCAN_CLI_PATH, PCAN_CLI_PATH, "simulate", "-o", out.c_str(), "--seed", "5", "--scans", "3", "--rows", "150",
              "--cols", "300", "-q", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
    ::kill(child, SIGINT);
    int status = 0;
    ::waitpid(child, &status, 0);
    interrupted += WIFSIGNALED(status) && WTERMSIG(status) == SIGINT;
    const auto now = snapshot(out);
    for (const auto& [name, bytes] : now) EXPECT_NE(name.front(), '.') << name << " left after " << delayMs << " ms";
    EXPECT_TRUE(now == older || now == newer) << "a mixed set after an interrupt at " << delayMs << " ms";
    if (now == newer) {  // back to the earlier set for the next try
      ASSERT_EQ(run("simulate -o " + out + " --seed 4 --scans 3 --rows 120 --cols 240 -q").status, 0);
    }
  }
  EXPECT_GT(interrupted, 0);  // the interrupts did land while it worked
}

// A room with labelled and locked work: detection by default takes only unlabelled points, and
// with --scope all it never makes an empty group; the printed table is what the files hold.
TEST(OutputSafety, SegmentPlanesLeavesLabelledWorkAlone) {
  const PacketFixture f;
  const auto floor = f.select("box --min -100,-100,-100 --max 100,100,0.05");
  const auto ball = f.select("sphere --center 0,0,0 --radius 1");
  ASSERT_GT(floor.size(), 1000u);
  const std::string ops = f.script("ops.txt",
                                   "create floor\nselect box --min -100,-100,-100 --max 100,100,0.05\nadd\nlabel . floor\n"
                                   "create ball\nselect sphere --center 0,0,0 --radius 1\nadd\nlock .\n");
  ASSERT_EQ(run("annotate -q " + f.pcf + " --ops " + ops + " --save").status, 0);
  const core::Labelling start = f.saved();
  const std::vector<std::uint32_t> labelled = membersOf(start, 1), locked = membersOf(start, 2);
  auto r = run("segment planes -q --json " + f.pcf + " -o " + f.pcf);  // in place
  ASSERT_EQ(r.status, 0) << r.output;
  core::Labelling l = f.saved();
  EXPECT_EQ(membersOf(l, 1), labelled);
  EXPECT_EQ(membersOf(l, 2), locked);
  EXPECT_GT(l.groups.size(), 4u);
  auto json = io::parseJson(r.output, "stdout");
  ASSERT_TRUE(json.ok()) << r.output;
  for (const auto& p : *json.value().find("planes")->asArray()) {
    const auto id = static_cast<std::uint32_t>(*p.find("group")->asNumber());
    EXPECT_EQ(membersOf(l, id).size(), static_cast<std::size_t>(*p.find("points")->asNumber()));
  }

  r = run("segment planes -q --json --scope all " + f.pcf + " -o " + f.dir.path("all.pcf"));
  ASSERT_EQ(r.status, 0) << r.output;
  l = f.saved("all");
  EXPECT_EQ(membersOf(l, 2), locked);
  json = io::parseJson(r.output, "stdout");
  ASSERT_TRUE(json.ok()) << r.output;
  // No group is empty unless it held points before and the planes, with --scope all, took them; the
  // output names those.
  std::set<std::uint32_t> emptied;
  for (const auto& id : *json.value().find("emptiedGroups")->asArray()) emptied.insert(static_cast<std::uint32_t>(*id.asNumber()));
  for (const auto& g : l.groups) {
    if (!emptied.contains(g.id)) {
      EXPECT_GT(membersOf(l, g.id).size(), 0u) << g.name << " is empty";
    }
  }
  EXPECT_GT(*json.value().find("refusedLocked")->asNumber(), 0.0);
  for (const auto& p : *json.value().find("planes")->asArray()) {
    const auto id = static_cast<std::uint32_t>(*p.find("group")->asNumber());
    EXPECT_GT(membersOf(l, id).size(), 0u);  // no result is made empty
    EXPECT_EQ(membersOf(l, id).size(), static_cast<std::size_t>(*p.find("points")->asNumber()));
  }
}

// Accepting the fit of a labelled group gives that group the shape in place, keeping its name,
// label and points; a locked group is refused and nothing is saved.
TEST(OutputSafety, SegmentFitAcceptKeepsTheGroupAndRefusesALockedOne) {
  const PacketFixture f;
  const std::string ops = f.script("ops.txt",
                                   "create patch\nselect box --min -1,-1,-0.1 --max 1,1,0.1\nadd\nlabel . floor\n"
                                   "create held\nselect box --min 1.5,-1,-0.1 --max 2.5,1,0.1\nadd\nlock .\n");
  ASSERT_EQ(run("annotate -q " + f.pcf + " --ops " + ops + " --save").status, 0);
  const core::Labelling before = f.saved();
  auto r = run("segment fit -q " + f.pcf + " --group patch --accept plane");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("accepted: group 1 (patch, label floor) is a plane of"), std::string::npos) << r.output;
  const core::Labelling after = f.saved();
  ASSERT_EQ(after.groups.size(), 2u);
  EXPECT_EQ(after.groups[0].name, "patch");
  EXPECT_EQ(after.groups[0].label, "floor");
  ASSERT_TRUE(after.groups[0].primitive);
  EXPECT_EQ(after.groups[0].primitive->type, core::PrimitiveType::Plane);
  EXPECT_EQ(membersOf(after, 1), membersOf(before, 1));
  r = run("segment fit -q " + f.pcf + " --group held --accept plane");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("held) is locked"), std::string::npos) << r.output;
  EXPECT_EQ(f.saved().groups, after.groups);
}

}  // namespace
}  // namespace pcan::cli

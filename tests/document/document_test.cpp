// The document (issue 13): opening any input, saving, the journal of every input kind, modified()
// through undo and redo, the temporary selection, and the defects a review found in the session
// it replaces.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <oneapi/tbb/global_control.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <future>
#include <atomic>
#include <tuple>
#include <thread>
#include <type_traits>

#include "annotation/fingerprint.h"
#include "document/document.h"
#include "document/plane_detection_job.h"
#include "document/dataset_loading.h"
#include "document/object_click.h"
#include "io/annotation/journal.h"
#include "io/dataset_io.h"
#include "selection/screen_selection.h"
#include "io/common/staged_files.h"
#include "io/packet/labelling_files.h"
#include "support/test_support.h"

namespace pcan::document {
namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_THREAD__)
// libtbb is not built with ThreadSanitizer, so the hand-over of a parallel loop's pieces to its
// workers is invisible to it and every loop reads as a race. Under TSan the loops run on the
// calling thread; the threads under test (the document's workers, index builds, a detection
// beside edits) are our own std::thread and std::async, which it sees whole.
class OneTbbThread : public testing::Environment {
 public:
  void SetUp() override {
    m_control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
  }
  void TearDown() override { m_control.reset(); }

 private:
  std::unique_ptr<tbb::global_control> m_control;
};
const testing::Environment* const kOneTbbThread = testing::AddGlobalTestEnvironment(new OneTbbThread);
#endif
using pcan::test::idRange;
using pcan::test::TempDir;

// A small PLY written by us, with normals (no estimation needed): 2 000 random points.
std::string writeCloud(const TempDir& dir, const std::string& name = "scan.ply") {
  core::Dataset d;
  d.cloud = pcan::test::makeRandomCloud(2000, 7);
  const std::string path = dir.path(name);
  EXPECT_TRUE(io::saveDataset(path, d).ok());
  return path;
}

OpenOptions quietOptions(const TempDir& dir) {
  OpenOptions o;
  o.stateFolder = dir.path("state");
  o.load.normals = document::NormalsOnLoad::Skip;
  return o;
}

std::unique_ptr<Document> openOrFail(const std::vector<std::string>& inputs, const OpenOptions& o) {
  auto d = Document::open(inputs, o);
  EXPECT_TRUE(d.ok()) << d.error().describe();
  return d ? std::move(d).value() : nullptr;
}

TemporarySelection points(std::uint32_t from, std::uint32_t to) { return {idRange(from, to), {}}; }

TEST(Document, IsNeitherCopiedNorMovedSoItsListenersNeverDangle) {
  // Defect 1: a journaling session moved left its journal writing into the dead object. The
  // document is held by unique_ptr and cannot move at all.
  static_assert(!std::is_move_constructible_v<Document> && !std::is_copy_constructible_v<Document>);
  static_assert(!std::is_move_assignable_v<Document> && !std::is_copy_assignable_v<Document>);
}

// What other programs write: a PLY with normals but no curvature. The load keeps the file's
// normals; the index cache estimates the curvature the one-click tools need (before, a one-click
// on such a file was refused with "object selection needs normals and curvature").
TEST(Document, APlyWithNormalsButNoCurvatureGetsItsCurvatureAndKeepsItsNormals) {
  TempDir dir;
  core::Dataset d;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      d.cloud.positions.push_back({0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), 0});
      // Up, each a little off in its own way: not what PCA would give, so kept normals show.
      const float dx = 0.002f * std::sin(static_cast<float>(i * 7 + j)), dy = 0.002f * std::cos(static_cast<float>(i + 3 * j));
      const float norm = std::sqrt(dx * dx + dy * dy + 1.0f);
      d.cloud.normals.push_back({dx / norm, dy / norm, 1.0f / norm});
    }
  }
  const std::string ply = dir.path("normals-only.ply");
  ASSERT_TRUE(io::saveDataset(ply, d).ok());
  OpenOptions o = quietOptions(dir);
  o.load.normals = document::NormalsOnLoad::WhenMissing;  // the window's default
  auto doc = openOrFail({ply}, o);
  ASSERT_TRUE(doc);
  const core::PointCloud& c = doc->dataset().cloud;
  EXPECT_TRUE(c.normals == d.cloud.normals);
  EXPECT_FALSE(c.hasCurvature());
  auto curvature = doc->indexes().curvature();
  ASSERT_TRUE(curvature.ok()) << curvature.error().describe();
  ASSERT_EQ(curvature.value().size(), c.pointCount());
  for (float k : curvature.value()) ASSERT_LT(k, 0.01f);  // a plane
  EXPECT_EQ(doc->indexes().builds(IndexKind::Curvature), 1u);
  auto clicked = objectAt(doc->indexes(), 1830, OneClick::SmoothSurface);
  ASSERT_TRUE(clicked.ok()) << clicked.error().describe();
  EXPECT_GT(clicked.value().size(), 3000u);
  EXPECT_EQ(doc->indexes().builds(IndexKind::Curvature), 1u);  // kept
}

TEST(Document, APlyKilledBeforeItsFirstSaveIsRecoveredAndSavedAsAPacket) {
  TempDir dir;
  const std::string ply = writeCloud(dir);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // a session that dies without saving
    auto d = Document::open({ply}, quietOptions(dir));
    if (!d || !d.value()->startJournal()) ::_exit(3);
    Document& doc = *d.value();
    doc.select(points(0, 500), selection::CombineMode::Replace);
    if (!doc.addSelectionToNewGroup("chair", "chair")) ::_exit(4);
    doc.select(points(400, 900), selection::CombineMode::Replace);
    if (!doc.addSelectionToNewGroup({}, "table")) ::_exit(5);
    ::kill(::getpid(), SIGKILL);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
  EXPECT_TRUE(fs::exists(ply + ".journal")) << "journaled beside the PLY";

  auto doc = openOrFail({ply}, quietOptions(dir));
  ASSERT_TRUE(doc);
  EXPECT_TRUE(doc->journalProblem().empty()) << doc->journalProblem();
  ASSERT_EQ(doc->recoverable(), 2u);
  EXPECT_FALSE(doc->packet());
  auto n = doc->recover();
  ASSERT_TRUE(n.ok()) << n.error().describe();
  EXPECT_TRUE(doc->modified());
  const auto& groups = doc->annotation().groups();
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups.begin()->second.attributes.label, "chair");
  EXPECT_EQ(groups.begin()->second.pointCount, 400u);  // 400-499 went to the table
  EXPECT_EQ(std::next(groups.begin())->second.pointCount, 500u);

  // Save refuses (no packet yet) and names Save As; Save As writes the packet.
  const auto refused = doc->save();
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("Save As"), std::string::npos) << refused.error().describe();
  ASSERT_TRUE(doc->saveAs(dir.path("room.pcf")).ok());
  EXPECT_FALSE(doc->modified());
  EXPECT_FALSE(fs::exists(ply + ".journal")) << "its work is in the packet";
  ASSERT_TRUE(doc->packet());
  EXPECT_EQ(doc->journalPath(), dir.path("room.journal"));
  const std::uint64_t saved = annotation::fingerprint(doc->annotation());
  doc.reset();
  auto packet = openOrFail({dir.path("room.pcf")}, quietOptions(dir));
  ASSERT_TRUE(packet);
  EXPECT_EQ(annotation::fingerprint(packet->annotation()), saved);
  EXPECT_EQ(packet->recoverable(), 0u);
}

TEST(Document, AJournalInTheStateFolderIsFoundAgainAndAChangedInputIsNotReplayed) {
  TempDir dir;
  const std::string ply = writeCloud(dir);
  OpenOptions o = quietOptions(dir);
  o.journalPlace = JournalPlace::StateFolder;
  {
    auto doc = openOrFail({ply}, o);
    ASSERT_TRUE(doc && doc->startJournal().ok());
    EXPECT_EQ(fs::path(doc->journalPath()).parent_path(), fs::path(dir.path("state")));
    doc->select(points(10, 20), selection::CombineMode::Replace);
    ASSERT_TRUE(doc->addSelectionToNewGroup().ok());
  }
  EXPECT_FALSE(fs::exists(ply + ".journal"));
  {
    auto doc = openOrFail({ply}, o);
    ASSERT_TRUE(doc);
    EXPECT_EQ(doc->recoverable(), 1u) << doc->journalProblem();
  }
  // The same path with other content (rewritten later): the journal names another input.
  fs::last_write_time(ply, fs::last_write_time(ply) + std::chrono::seconds(5));
  auto doc = openOrFail({ply}, o);
  ASSERT_TRUE(doc);
  EXPECT_EQ(doc->recoverable(), 0u);
  EXPECT_NE(doc->journalProblem().find("input changed"), std::string::npos) << doc->journalProblem();
}

TEST(Document, ALabelKeyMakesANewInstanceOrAddsToTheLastGroupOfThatLabel) {
  TempDir dir;
  auto doc = openOrFail({writeCloud(dir)}, quietOptions(dir));
  ASSERT_TRUE(doc);
  doc->select(points(0, 100), selection::CombineMode::Replace);
  auto first = doc->addSelectionAsNewInstance("chair");
  ASSERT_TRUE(first.ok()) << first.error().describe();
  doc->select(points(100, 150), selection::CombineMode::Replace);
  auto table = doc->addSelectionToLastLabelled("table");  // no table yet: a new one
  ASSERT_TRUE(table.ok());
  doc->select(points(200, 300), selection::CombineMode::Replace);
  auto second = doc->addSelectionAsNewInstance("chair");
  ASSERT_TRUE(second.ok());
  EXPECT_NE(first.value(), second.value()) << "two chairs are two groups";
  const auto& groups = doc->annotation().groups();
  EXPECT_EQ(groups.at(first.value()).attributes.name, "chair 1");
  EXPECT_EQ(groups.at(second.value()).attributes.name, "chair 2");
  EXPECT_EQ(groups.at(table.value()).attributes.name, "table 1");
  EXPECT_EQ(groups.at(table.value()).attributes.label, "table");

  // With the modifier: into the chair made last, even when an older one came back into view.
  doc->select(points(300, 340), selection::CombineMode::Replace);
  auto into = doc->addSelectionToLastLabelled("chair");
  ASSERT_TRUE(into.ok());
  EXPECT_EQ(into.value(), second.value());
  EXPECT_EQ(groups.at(second.value()).pointCount, 140u);
  EXPECT_EQ(groups.at(first.value()).pointCount, 100u);
  EXPECT_EQ(groups.size(), 3u);

  // A locked last chair takes nothing (refused, naming it), and no other group is made instead.
  const std::uint32_t locked[1] = {second.value()};
  ASSERT_TRUE(doc->annotation().setLocked(locked, true).ok());
  doc->select(points(0, 10), selection::CombineMode::Replace);
  std::size_t refused = 0;
  auto refusedInto = doc->addSelectionToLastLabelled("chair", &refused);
  ASSERT_FALSE(refusedInto.ok()) << "a locked group takes no points";
  EXPECT_NE(refusedInto.error().message.find("chair 2"), std::string::npos) << refusedInto.error().describe();
  EXPECT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups.at(first.value()).pointCount, 100u);
}

TEST(Document, WorkDiscardedOnPurposeIsNotOfferedBackButACrashedSessionsIs) {
  TempDir dir;
  const std::string ply = writeCloud(dir);
  {
    auto doc = openOrFail({ply}, quietOptions(dir));
    ASSERT_TRUE(doc && doc->startJournal().ok());
    doc->select(points(0, 100), selection::CombineMode::Replace);
    ASSERT_TRUE(doc->addSelectionToNewGroup().ok());
    // Destroyed without a save, as a killed window: the journal stays.
  }
  {
    auto doc = openOrFail({ply}, quietOptions(dir));
    ASSERT_TRUE(doc);
    EXPECT_EQ(doc->recoverable(), 1u);
    ASSERT_TRUE(doc->recover().ok());
    // The person closes and answers "Discard".
    ASSERT_TRUE(doc->discardJournal().ok());
    EXPECT_FALSE(doc->journaling());
    EXPECT_FALSE(fs::exists(doc->journalPath()));
  }
  auto doc = openOrFail({ply}, quietOptions(dir));
  ASSERT_TRUE(doc);
  EXPECT_EQ(doc->recoverable(), 0u);
  EXPECT_TRUE(doc->journalProblem().empty()) << doc->journalProblem();
  EXPECT_TRUE(doc->discardJournal().ok()) << "no journal to remove is not an error";
}

TEST(Document, ASaveWrittenOnAWorkerIsMarkedSavedOnlyIfNothingWasEditedMeanwhile) {
  TempDir dir;
  const std::string ply = writeCloud(dir);
  auto doc = openOrFail({ply}, quietOptions(dir));
  ASSERT_TRUE(doc && doc->startJournal().ok());
  doc->select(points(0, 300), selection::CombineMode::Replace);
  ASSERT_TRUE(doc->addSelectionToNewGroup("chair", "chair").ok());
  const std::uint64_t taken = annotation::fingerprint(doc->annotation());

  // Save As on a worker thread, the document untouched meanwhile.
  auto p = doc->prepareSave(dir.path("room.pcf"));
  ASSERT_TRUE(p.ok()) << p.error().describe();
  core::Status written;
  std::thread worker([&] { written = Document::writeSave(*p.value()); });
  worker.join();
  ASSERT_TRUE(written.ok()) << written.error().describe();
  EXPECT_TRUE(doc->modified()) << "not saved until finished";
  ASSERT_TRUE(doc->finishSave(*p.value()).ok());
  EXPECT_FALSE(doc->modified());
  ASSERT_TRUE(doc->packet());
  EXPECT_EQ(doc->journalPath(), dir.path("room.journal"));

  // A Save whose annotation changes before it finishes: the files hold the state taken, and the
  // work stays modified (and journaled).
  auto q = doc->prepareSave();
  ASSERT_TRUE(q.ok());
  ASSERT_TRUE(Document::writeSave(*q.value()).ok());
  doc->select(points(500, 600), selection::CombineMode::Replace);
  ASSERT_TRUE(doc->addSelectionToNewGroup().ok());
  const auto refused = doc->finishSave(*q.value());
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("edited while it was being saved"), std::string::npos);
  EXPECT_TRUE(doc->modified());
  doc.reset();
  auto reopened = openOrFail({dir.path("room.pcf")}, quietOptions(dir));
  ASSERT_TRUE(reopened);
  EXPECT_EQ(annotation::fingerprint(reopened->annotation()), taken);
  EXPECT_EQ(reopened->recoverable(), 1u) << "the edit after the save is in the journal";
}

TEST(Document, ModifiedFollowsTheHistoryNotAFlag) {
  TempDir dir;
  const std::string ply = writeCloud(dir);
  auto doc = openOrFail({ply}, quietOptions(dir));
  ASSERT_TRUE(doc && doc->startJournal().ok());
  annotation::Annotation& a = doc->annotation();
  EXPECT_FALSE(doc->modified());
  const std::uint32_t g = a.createGroup().value();
  EXPECT_TRUE(doc->modified());
  ASSERT_TRUE(doc->saveAs(dir.path("room.pcf")).ok());
  EXPECT_FALSE(doc->modified());
  ASSERT_TRUE(a.setLabel(std::vector<std::uint32_t>{g}, "wall").ok());
  EXPECT_TRUE(doc->modified());
  ASSERT_TRUE(a.undo().ok());
  EXPECT_FALSE(doc->modified()) << "undone back to the saved state";
  ASSERT_TRUE(a.undo().ok());
  EXPECT_TRUE(doc->modified()) << "before the saved state";
  ASSERT_TRUE(a.redo().ok());
  EXPECT_FALSE(doc->modified());
  ASSERT_TRUE(a.redo().ok());
  EXPECT_TRUE(doc->modified()) << "redone past it";
  ASSERT_TRUE(a.undo().ok());
  // Showing and hiding is view state: no undo step, not a modification.
  ASSERT_TRUE(a.setVisible(std::vector<std::uint32_t>{g}, false).ok());
  EXPECT_FALSE(doc->modified());
  EXPECT_TRUE(a.canRedo()) << "the redo branch survives a hide";
  // A new edit after undoing below the saved state: the saved state cannot come back.
  ASSERT_TRUE(a.undo().ok());
  ASSERT_TRUE(a.createGroup().ok());
  ASSERT_TRUE(a.undo().ok());
  EXPECT_TRUE(doc->modified());
}

TEST(Document, AFailedJournalAppendIsReportedAndSavingStillWorks) {
  // Defect 2: the first append error was latched and refused every later save.
  TempDir dir;
  const std::string ply = writeCloud(dir);
  auto doc = openOrFail({ply}, quietOptions(dir));
  ASSERT_TRUE(doc && doc->startJournal().ok());
  ASSERT_TRUE(doc->saveAs(dir.path("room.pcf")).ok());
  // A disk that fills up: no file may grow past 64 KiB from now on (and the signal is ignored, so
  // the write fails with EFBIG as on a full disk).
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  rlimit small = old;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  // 40 000 points... the cloud has 2 000: many adds, each journaled, until one no longer fits.
  const std::uint32_t g = doc->annotation().createGroup().value();
  for (int i = 0; i < 200 && doc->journalWarning().empty(); ++i) {
    doc->select(points(0, 2000), selection::CombineMode::Replace);
    ASSERT_TRUE(doc->addSelectionTo(g).ok());
    ASSERT_TRUE(doc->annotation().undo().ok());
  }
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
  std::signal(SIGXFSZ, SIG_DFL);
  ASSERT_FALSE(doc->journalWarning().empty()) << "the journal never filled up";
  EXPECT_NE(doc->journalWarning().find("only in memory"), std::string::npos) << doc->journalWarning();
  EXPECT_FALSE(doc->journaling());
  ASSERT_TRUE(doc->annotation().redo().ok());
  const auto saved = doc->save();
  ASSERT_TRUE(saved.ok()) << saved.error().describe();
  EXPECT_TRUE(doc->journalWarning().empty());
  EXPECT_TRUE(doc->journaling()) << "a new journal from the saved state";
  EXPECT_FALSE(doc->modified());
  auto l = io::readLabelling(dir.path("room.glf"), dir.path("room.slf"), 2000, {});
  ASSERT_TRUE(l.ok()) << l.error().describe();
  EXPECT_EQ(l.value().pointGroup[1999], g);
}

// Defect 3: a save renamed its files one by one, so a crash between two renames left a GLF of
// one save beside an SLF (or a journal) of another. Killed after each of its renames, a save (in
// place: GLF, SLF, journal; and Save As: PMFs, PCF, GLF, SLF, journal) is finished on the next
// open: the new state, a journal that fits it, no record left.
void crashAfterRenames(std::size_t renamed);
std::size_t g_crashAt = 0;
void crashAfterRenames(std::size_t renamed) {
  if (renamed == g_crashAt) ::kill(::getpid(), SIGKILL);
}

class SaveCrash : public testing::TestWithParam<std::tuple<bool, std::size_t>> {};

TEST_P(SaveCrash, IsFinishedOnTheNextOpen) {
  const auto [saveAs, crashAt] = GetParam();
  TempDir dir;
  const std::string ptx = dir.path("scan.ptx");
  pcan::test::writeBytes(ptx, pcan::test::readBytes(PCAN_SAMPLE_PTX));  // two maps: two PMFs
  std::uint64_t savedBefore = 0;
  {
    auto doc = openOrFail({ptx}, quietOptions(dir));
    ASSERT_TRUE(doc && doc->saveAs(dir.path("room.pcf")).ok());
    savedBefore = annotation::fingerprint(doc->annotation());
  }
  const std::string target = saveAs ? dir.path("copy.pcf") : dir.path("room.pcf");
  int pipe[2];
  ASSERT_EQ(::pipe(pipe), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe[0]);
    auto d = Document::open({dir.path("room.pcf")}, quietOptions(dir));
    if (!d || !d.value()->startJournal()) ::_exit(3);
    Document& doc = *d.value();
    doc.select(points(0, 700), selection::CombineMode::Replace);
    if (!doc.addSelectionToNewGroup("wall", "wall")) ::_exit(4);
    const std::uint64_t print = annotation::fingerprint(doc.annotation());
    if (::write(pipe[1], &print, sizeof print) != sizeof print) ::_exit(5);
    g_crashAt = crashAt;
    io::StagedFileSet::setRenameObserverForTests(crashAfterRenames);
    (void)(saveAs ? doc.saveAs(target) : doc.save());
    ::_exit(0);  // the save had fewer renames than crashAt
  }
  ::close(pipe[1]);
  std::uint64_t savedAfter = 0;
  const bool got = ::read(pipe[0], &savedAfter, sizeof savedAfter) == sizeof savedAfter;
  ::close(pipe[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(got) << "the child failed before its save: " << status;
  const bool crashed = WIFSIGNALED(status);
  auto doc = openOrFail({target}, quietOptions(dir));
  ASSERT_TRUE(doc) << "crash after " << crashAt << " renames";
  EXPECT_EQ(annotation::fingerprint(doc->annotation()), savedAfter) << "crash after " << crashAt << " renames";
  EXPECT_NE(savedAfter, savedBefore);
  EXPECT_TRUE(doc->journalProblem().empty()) << doc->journalProblem();
  EXPECT_EQ(doc->recoverable(), 0u);
  for (const auto& entry : fs::directory_iterator(dir.root())) {
    EXPECT_EQ(entry.path().string().find(".commit"), std::string::npos) << entry.path();
    EXPECT_EQ(entry.path().string().find(".staged."), std::string::npos) << entry.path();
  }
  if (!crashed) {
    EXPECT_GT(crashAt, saveAs ? 5u : 3u) << "every crash point of the save was reached";
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRename, SaveCrash,
                         testing::Combine(testing::Bool(), testing::Values(std::size_t{0}, std::size_t{1},
                                                                          std::size_t{2}, std::size_t{3},
                                                                          std::size_t{4}, std::size_t{5})));

TEST(Document, SaveAsRefusesToWriteOverItsInputAndSaveWritesThePacketInPlace) {
  TempDir dir;
  const std::string ply = writeCloud(dir);
  auto doc = openOrFail({ply}, quietOptions(dir));
  ASSERT_TRUE(doc);
  const std::string before = pcan::test::readBytes(ply);
  EXPECT_FALSE(doc->saveAs(ply).ok());
  EXPECT_FALSE(doc->saveAs(dir.path("room.ply")).ok()) << "not a .pcf";
  EXPECT_EQ(pcan::test::readBytes(ply), before);
  ASSERT_TRUE(doc->saveAs(dir.path("room.pcf")).ok());
  ASSERT_TRUE(doc->annotation().createGroup().ok());
  ASSERT_TRUE(doc->save().ok());
  auto again = openOrFail({dir.path("room.glf")}, quietOptions(dir));  // a packet opens by its GLF too
  ASSERT_TRUE(again);
  EXPECT_EQ(again->annotation().groups().size(), 1u);
  EXPECT_EQ(again->packet()->pcf, dir.path("room.pcf"));
}

// A failed save (the GLF's name taken by a folder) says so, replaces nothing, and leaves the work
// modified and journaled; once the cause is gone, Save works.
TEST(Document, AFailedSaveLeavesThePreviousFilesAndTheWork) {
  TempDir dir;
  auto doc = openOrFail({writeCloud(dir)}, quietOptions(dir));
  ASSERT_TRUE(doc && doc->startJournal().ok());
  EXPECT_FALSE(doc->saveAs(dir.path("missing/room.pcf")).ok()) << "no such folder";
  ASSERT_TRUE(doc->saveAs(dir.path("room.pcf")).ok());
  const std::string slf = pcan::test::readBytes(dir.path("room.slf"));
  doc->select(points(0, 10), selection::CombineMode::Replace);
  ASSERT_TRUE(doc->addSelectionToNewGroup({}, "wall").ok());
  fs::remove(dir.path("room.glf"));
  fs::create_directory(dir.path("room.glf"));
  const auto failed = doc->save();
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().describe().find("room.glf"), std::string::npos) << failed.error().describe();
  EXPECT_EQ(pcan::test::readBytes(dir.path("room.slf")), slf) << "the SLF of the set stayed as it was";
  EXPECT_TRUE(doc->modified());
  EXPECT_TRUE(doc->journaling());
  fs::remove(dir.path("room.glf"));
  ASSERT_TRUE(doc->save().ok());
  EXPECT_FALSE(doc->modified());
  auto again = openOrFail({dir.path("room.pcf")}, quietOptions(dir));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->annotation().groups().size(), 1u);
}

TEST(Document, OpensAPlyWithAGlfAndSlfPairAndRefusesHalfAPair) {
  TempDir dir;
  const std::string ply = writeCloud(dir);
  annotation::Annotation a(2000, {});
  const std::uint32_t g = a.createGroup().value();
  ASSERT_TRUE(a.add(g, idRange(5, 50)).ok());
  ASSERT_TRUE(io::writeLabelling(dir.path("l.glf"), dir.path("l.slf"), a.toLabelling()).ok());
  OpenOptions o = quietOptions(dir);
  o.glf = dir.path("l.glf");
  auto half = Document::open({ply}, o);
  ASSERT_FALSE(half.ok());
  o.slf = dir.path("l.slf");
  auto doc = openOrFail({ply}, o);
  ASSERT_TRUE(doc);
  EXPECT_EQ(annotation::fingerprint(doc->annotation()), annotation::fingerprint(a));
  EXPECT_FALSE(doc->modified());
}

TEST(Document, TheTemporarySelectionGoesIntoOutOfAndIntoNewGroupsOneStepEach) {
  TempDir dir;
  auto doc = openOrFail({writeCloud(dir)}, quietOptions(dir));
  ASSERT_TRUE(doc);
  annotation::Annotation& a = doc->annotation();
  int heard = 0;
  doc->subscribeSelection([&](const TemporarySelection&) { ++heard; });
  doc->select(points(0, 100), selection::CombineMode::Replace);
  doc->select(points(50, 150), selection::CombineMode::Add);
  doc->select(points(0, 10), selection::CombineMode::Subtract);
  EXPECT_EQ(doc->selection().points, idRange(10, 150));
  doc->select(points(100, 400), selection::CombineMode::Intersect);
  EXPECT_EQ(doc->selection().points, idRange(100, 150));
  EXPECT_EQ(heard, 4);
  doc->select(points(0, 300), selection::CombineMode::Replace);
  const std::size_t steps = a.undoSteps().size();
  const auto floor = doc->addSelectionToNewGroup("floor", "floor");
  ASSERT_TRUE(floor.ok());
  EXPECT_EQ(a.undoSteps().size(), steps + 1);
  EXPECT_EQ(a.group(floor.value())->attributes.label, "floor");
  EXPECT_EQ(a.group(floor.value())->pointCount, 300u);
  // A locked group keeps its points when the selection leaves every group it touches.
  doc->select(points(200, 260), selection::CombineMode::Replace);
  const auto locked = doc->addSelectionToNewGroup("locked");
  ASSERT_TRUE(locked.ok());
  ASSERT_TRUE(a.setLocked(std::vector<std::uint32_t>{locked.value()}, true).ok());
  doc->select(points(150, 400), selection::CombineMode::Replace);
  std::size_t refused = 0;
  const auto removed = doc->removeSelectionFromGroups(&refused);
  ASSERT_TRUE(removed.ok());
  EXPECT_EQ(removed.value(), 90u);  // 150-199 and 260-299 of the floor
  EXPECT_EQ(refused, 60u);
  EXPECT_EQ(a.group(floor.value())->pointCount, 150u);
  EXPECT_EQ(a.group(locked.value())->pointCount, 60u);
  doc->clearSelection();
  EXPECT_TRUE(doc->selection().empty());
}

TEST(Document, TheRegionHierarchyIsBuiltOnceForAHundredQueriesFromAnyThread) {
  TempDir dir;
  OpenOptions o = quietOptions(dir);
  auto doc = openOrFail({PCAN_SAMPLE_PTX}, o);
  ASSERT_TRUE(doc);
  IndexCache& indexes = doc->indexes();
  std::vector<std::thread> threads;
  std::atomic<int> built{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 25; ++i) {
        auto h = indexes.regionHierarchy(0, selection::Similarity::Colour);
        if (h && h.value()) ++built;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(built.load(), 100);
  EXPECT_EQ(indexes.builds(IndexKind::RegionHierarchy), 1u);
  EXPECT_FALSE(indexes.regionHierarchy(7, selection::Similarity::Colour).ok()) << "no map 7";
  // The screen index of the current camera: kept while it stays, built again when it moves, and
  // the same selection as the one-shot tool.
  const auto& cloud = doc->dataset().cloud;
  const selection::Camera camera = selection::Camera::lookingAt({4, 3, 2}, {0, 0, 1}, 60, 320, 240);
  auto screen = indexes.screenIndex(camera, {});
  ASSERT_TRUE(screen.ok()) << screen.error().describe();
  EXPECT_EQ(indexes.screenIndex(camera, {}).value(), screen.value());
  const auto picked = screen.value()->rectangle(40, 30, 280, 200);
  auto oneShot = selection::selectRectangle(camera, cloud, *indexes.octree(), 40, 30, 280, 200, {});
  ASSERT_TRUE(oneShot.ok());
  EXPECT_EQ(picked.ids, oneShot.value().ids);
  EXPECT_GT(picked.ids.size(), 100u);
  const selection::Camera moved = selection::Camera::lookingAt({4, 3.1, 2}, {0, 0, 1}, 60, 320, 240);
  ASSERT_TRUE(indexes.screenIndex(moved, {}).ok());
  EXPECT_EQ(indexes.builds(IndexKind::ScreenIndex), 2u);
  // Built ahead on a worker (the window, when its camera rests): the press that follows finds it,
  // built once, whichever of the two comes first.
  const selection::Camera resting = selection::Camera::lookingAt({3, 4, 2}, {0, 0, 1}, 60, 320, 240);
  indexes.prepareScreenIndex(resting, {});
  auto prepared = indexes.screenIndex(resting, {});
  ASSERT_TRUE(prepared.ok());
  EXPECT_EQ(indexes.builds(IndexKind::ScreenIndex), 3u);
  EXPECT_EQ(indexes.screenIndex(resting, {}).value(), prepared.value());
  // An index outlives the document that built it, and its data with it.
  const std::shared_ptr<const spatial::KdTree> tree = indexes.kdTree();
  ASSERT_TRUE(tree);
  const std::size_t count = doc->dataset().cloud.pointCount();
  doc.reset();
  EXPECT_EQ(tree->pointCount(), count);
  EXPECT_EQ(tree->knn(Eigen::Vector3f(0, 0, 0), 3).size(), 3u);
}


// Threads: a plane detection runs on a worker while the person goes on editing; its planes then
// come back as one step over the annotation as it is, and a group locked meanwhile keeps its
// points. Run under ThreadSanitizer too (scripts/test).
TEST(Document, APlaneDetectionRunsWhileEditsAreAppliedAndComesBackAsOneStep) {
  TempDir dir;
  OpenOptions o = quietOptions(dir);
  o.load.normals = document::NormalsOnLoad::WhenMissing;  // detection needs them
  auto doc = openOrFail({PCAN_SAMPLE_PTX}, o);
  ASSERT_TRUE(doc);
  doc->indexes().prepare();  // index builds on a worker as well
  annotation::Annotation& a = doc->annotation();
  const auto n = static_cast<std::uint32_t>(doc->dataset().cloud.pointCount());
  segmentation::PlaneDetectionOptions options;
  PlaneDetectionJob job(*doc, segmentation::SegmentScope::Unlabelled, options);
  // Edits while it runs: a locked group of the first tenth of the points, and more undone and redone.
  doc->select(points(0, n / 10), selection::CombineMode::Replace);
  const std::uint32_t kept = doc->addSelectionToNewGroup("kept").value();
  ASSERT_TRUE(a.setLocked(std::vector<std::uint32_t>{kept}, true).ok());
  int edits = 0;
  do {
    doc->select(points(n / 2, n / 2 + 100), selection::CombineMode::Replace);
    ASSERT_TRUE(doc->addSelectionToNewGroup().ok());
    ASSERT_TRUE(a.undo().ok());
    ASSERT_TRUE(a.redo().ok());
    ++edits;
  } while (!job.ready() && edits < 100000);
  const std::size_t steps = a.undoSteps().size();
  auto planes = job.apply(*doc);
  ASSERT_TRUE(planes.ok()) << planes.error().describe();
  EXPECT_GT(planes.value().groups.size(), 0u);
  EXPECT_EQ(a.undoSteps().size(), steps + 1) << "one step";
  EXPECT_EQ(a.group(kept)->pointCount, n / 10) << "the locked group kept its points";
  EXPECT_GT(planes.value().refusedLocked, 0u) << "the detection started before the lock saw those points";
  EXPECT_FALSE(job.apply(*doc).ok()) << "a result is applied once";
  // And a job cancelled at once changes nothing.
  PlaneDetectionJob cancelled(*doc, segmentation::SegmentScope::All, options);
  cancelled.cancel();
  const std::uint64_t before = annotation::fingerprint(a);
  auto none = cancelled.apply(*doc);
  if (!none.ok()) {
    EXPECT_EQ(annotation::fingerprint(a), before);
  }
}


// The window applies the planes in two halves: planned on a worker (edits blocked), committed on
// the document's thread with the journal record the worker encoded. The journal then replays to
// the same state. A plan that an edit made stale is planned again at the commit.
TEST(Document, PlanesPlannedOnAWorkerAreJournaledAndAStalePlanIsMadeAgain) {
  TempDir dir;
  OpenOptions o = quietOptions(dir);
  o.load.normals = document::NormalsOnLoad::WhenMissing;
  auto doc = openOrFail({PCAN_SAMPLE_PTX}, o);
  ASSERT_TRUE(doc);
  ASSERT_TRUE(doc->startJournal(true).ok());
  annotation::Annotation& a = doc->annotation();
  const auto n = static_cast<std::uint32_t>(doc->dataset().cloud.pointCount());
  const io::JournalBase base = io::journalBaseOf(a);
  const std::uint64_t start = annotation::fingerprint(a);

  PlaneDetectionJob fresh(*doc, segmentation::SegmentScope::Unlabelled, {});
  auto planned = std::async(std::launch::async, [&] { return fresh.plan(*doc); }).get();  // as on a worker
  ASSERT_TRUE(planned.ok()) << planned.error().describe();
  EXPECT_EQ(annotation::fingerprint(a), start) << "a plan changes nothing";
  auto made = fresh.commit(*doc, std::move(planned).value());
  ASSERT_TRUE(made.ok()) << made.error().describe();
  EXPECT_GT(made.value().groups.size(), 0u);
  EXPECT_FALSE(fresh.commit(*doc, {}).ok()) << "committed once";

  PlaneDetectionJob stale(*doc, segmentation::SegmentScope::All, {});
  auto old = stale.plan(*doc);
  ASSERT_TRUE(old.ok());
  doc->select(points(0, n / 20), selection::CombineMode::Replace);
  const std::uint32_t kept = doc->addSelectionToNewGroup("kept").value();
  ASSERT_TRUE(a.setLocked(std::vector<std::uint32_t>{kept}, true).ok());
  const std::size_t steps = a.undoSteps().size();
  auto again = stale.commit(*doc, std::move(old).value());
  ASSERT_TRUE(again.ok()) << again.error().describe();
  EXPECT_EQ(a.undoSteps().size(), steps + 1);
  EXPECT_EQ(a.group(kept)->pointCount, n / 20) << "planned again: the group locked since keeps its points";

  ASSERT_TRUE(doc->syncJournal().ok());
  auto journal = io::readJournal(doc->journalPath());
  ASSERT_TRUE(journal.ok()) << journal.error().describe();
  annotation::Annotation replayed(n, a.mapPixelCounts());
  ASSERT_EQ(io::journalBaseOf(replayed), base);
  // The document's journal names its input too: the base it starts from is the expected one.
  auto replay = io::replayJournal(replayed, journal.value(), journal.value().base);
  ASSERT_TRUE(replay.ok()) << replay.error().describe();
  EXPECT_EQ(replay.value(), 4u) << "the two plane steps, the new group and the lock";
  EXPECT_EQ(annotation::fingerprint(replayed), annotation::fingerprint(a));
  (void)doc->discardJournal();
}

// Defect 6: exceptions escaped through Result APIs. Memory that runs out (an address-space limit
// in a child process) while an index is built, a plane detection runs or a packet is saved ends as
// an error naming the operation, never as an exception through the caller or a crash.
TEST(Document, RunningOutOfMemoryIsAnErrorNotACrash) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the sanitizers reserve more address space than the limit this test sets";
#else
  TempDir dir;
  const std::string ply = writeCloud(dir);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto d = Document::open({ply}, quietOptions(dir));
    if (!d) ::_exit(3);
    Document& doc = *d.value();
    rlimit limit{};
    ::getrlimit(RLIMIT_AS, &limit);
    std::ifstream status("/proc/self/statm");
    std::size_t pages = 0;
    status >> pages;
    limit.rlim_cur = pages * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE)) + (8u << 20);  // the hoard's index
    // Whatever the heap still holds free (earlier tests gave memory back) is taken too, in 4 KiB
    // pieces, and 16 KiB of it given back: room for small things, not for the 128 KiB of 16
    // neighbours of 2 000 points.
    std::vector<std::unique_ptr<char[]>> hoard;
    hoard.reserve(1u << 20);
    if (::setrlimit(RLIMIT_AS, &limit) != 0) ::_exit(4);
    try {
      while (hoard.size() < hoard.capacity()) hoard.push_back(std::make_unique<char[]>(4096));
    } catch (const std::bad_alloc&) {
    }
    for (int k = 0; k < 4 && !hoard.empty(); ++k) hoard.pop_back();
    auto graph = doc.indexes().neighbourGraph();
    auto saved = doc.saveAs(dir.path("room.pcf"));
    // The graph cannot fit; the save may or may not: an error either way, never a throw.
    const bool named = !graph.ok() && graph.error().message.find("out of memory") != std::string::npos &&
                       (saved.ok() || saved.error().message.find("saving: out of memory") != std::string::npos);
    std::fprintf(stderr, "graph: %s; save: %s\n", graph.ok() ? "built" : graph.error().describe().c_str(),
                 saved.ok() ? "saved" : saved.error().describe().c_str());
    ::_exit(named ? 0 : 6);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
#endif
}

}  // namespace
}  // namespace pcan::document

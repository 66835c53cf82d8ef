#include "io/annotation/journal.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "annotation/fingerprint.h"
#include "random_session.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

using annotation::Annotation;
using annotation::Change;
using annotation::ChangeNotice;
using annotation::test::kMaps;
using annotation::test::kPoints;
using annotation::test::Session;

// A session of `steps` random operations journaled to `path`; returns the changes in order (as
// the journal holds them) and the annotation's state after each.
struct Recorded {
  std::vector<Change> changes;
  std::vector<std::uint64_t> stateAfter;  // stateAfter[k]: after k changes (stateAfter[0]: the start)
};

Recorded journaledSession(const std::string& path, int steps, std::uint32_t seed) {
  Recorded r;
  Annotation a(kPoints, kMaps);
  auto writer = JournalWriter::begin(path, journalBaseOf(a));
  EXPECT_TRUE(writer.ok());
  r.stateAfter.push_back(annotation::fingerprint(a));
  a.subscribe([&](const ChangeNotice& n) {
    const Change& c = *n.change;
    const bool forward = n.forward;
    EXPECT_TRUE(writer.value().append(c, forward).ok());
    r.changes.push_back(forward ? c : annotation::inverted(c));
  });
  Session session(seed);
  for (int i = 0; i < steps; ++i) {
    const std::size_t before = r.changes.size();
    session.step(a);
    if (r.changes.size() != before) r.stateAfter.push_back(annotation::fingerprint(a));
  }
  return r;
}

TEST(Journal, RecordsEveryChangeAndReplaysToTheSameState) {
  const test::TempDir dir;
  const std::string path = dir.path("a.journal");
  const Recorded r = journaledSession(path, 1500, 7);
  auto j = readJournal(path);
  ASSERT_TRUE(j.ok()) << j.error().describe();
  EXPECT_EQ(j.value().changes, r.changes);
  EXPECT_EQ(j.value().droppedBytes, 0u);
  EXPECT_TRUE(j.value().dropReason.empty());
  Annotation replayed(kPoints, kMaps);
  auto n = replayJournal(replayed, j.value());
  ASSERT_TRUE(n.ok()) << n.error().describe();
  EXPECT_EQ(n.value(), r.changes.size());
  EXPECT_EQ(annotation::fingerprint(replayed), r.stateAfter.back());
}

// A crash can cut the last record anywhere: whatever the cut, the whole records before it are
// replayed and the torn one is dropped, never misread. A damaged byte drops its record and all after.
// An undo is journaled as the inverted change, encoded without copying it: the same bytes.
TEST(Journal, AnUndoIsEncodedAsItsInverse) {
  Annotation a(kPoints, kMaps);
  std::size_t backward = 0;
  a.subscribe([&](const ChangeNotice& n) {
    ChangeBytes direct, viaCopy;
    encodeChange(*n.change, n.forward, direct);
    encodeChange(n.forward ? *n.change : annotation::inverted(*n.change), true, viaCopy);
    EXPECT_EQ(direct, viaCopy) << n.change->description;
    backward += !n.forward;
  });
  Session session(11);
  for (int i = 0; i < 800; ++i) session.step(a);
  EXPECT_GT(backward, 50u) << "the session undoes";
}

// Records of millions of points are written on the writer's thread; smaller ones appended after
// them wait their turn, and sync() returns once every one is in the file, in order.
TEST(Journal, LargeRecordsAreWrittenBehindTheCallerInOrder) {
  const test::TempDir dir;
  const std::string path = dir.path("big.journal");
  constexpr std::uint32_t kMany = 600'000;  // 7 MB a record: over JournalWriter::kBackgroundBytes
  Annotation a(kMany, {});
  const JournalBase base = journalBaseOf(a);
  std::vector<Change> expected;
  {
    auto writer = JournalWriter::begin(path, base);
    ASSERT_TRUE(writer.ok());
    a.subscribe([&](const ChangeNotice& n) {
      expected.push_back(n.forward ? *n.change : annotation::inverted(*n.change));
      // Every other large record is encoded beforehand, as a worker that planned it does.
      const bool encodedBefore = n.forward && n.change->points.size() > 100'000 && expected.size() % 2 == 1;
      EXPECT_TRUE((encodedBefore ? writer.value().append(JournalWriter::encodeRecord(*n.change))
                                 : writer.value().append(*n.change, n.forward))
                      .ok());
    });
    std::vector<annotation::NewGroup> groups(2);
    groups[0].points = test::idRange(0, kMany / 2);
    groups[1].points = test::idRange(kMany / 2, kMany);
    for (int round = 0; round < 3; ++round) {
      ASSERT_TRUE(a.createGroups(groups, "halves").ok());
      const std::uint32_t g = a.nextGroupId() - 1;
      ASSERT_TRUE(a.rename(g, "second half " + std::to_string(round)).ok());  // small, queued behind
      ASSERT_TRUE(a.undo().ok());
      ASSERT_TRUE(a.undo().ok());  // large again, inverted
      ASSERT_TRUE(a.redo().ok());
    }
    ASSERT_TRUE(writer.value().sync().ok());
    EXPECT_EQ(writer.value().recordCount(), expected.size());
    auto j = readJournal(path);
    ASSERT_TRUE(j.ok()) << j.error().describe();
    EXPECT_EQ(j.value().changes, expected) << "all written by sync(), in order";
  }
  auto j = readJournal(path);
  ASSERT_TRUE(j.ok());
  Annotation replayed(kMany, {});
  ASSERT_TRUE(replayJournal(replayed, j.value()).ok());
  EXPECT_EQ(annotation::fingerprint(replayed), annotation::fingerprint(a));
}

TEST(Journal, ATornOrDamagedTailIsDroppedNeverMisread) {
  const test::TempDir dir;
  const std::string path = dir.path("a.journal");
  const Recorded r = journaledSession(path, 200, 11);
  const std::string bytes = test::readBytes(path);
  auto whole = parseJournal(bytes.data(), bytes.size(), "a.journal");
  ASSERT_TRUE(whole.ok());
  ASSERT_GE(r.changes.size(), 20u);
  // Cut at every byte of the last 600, then at every 97th of the 60 000 before (each kept count
  // replayed once).
  std::size_t replayedFor = r.changes.size();
  for (std::size_t cut = bytes.size() - 1; cut + 60000 > bytes.size() && cut > 40;
       cut -= bytes.size() - cut < 600 ? 1 : 97) {
    auto j = parseJournal(bytes.data(), cut, "a.journal");
    ASSERT_TRUE(j.ok());
    const std::size_t kept = j.value().changes.size();
    ASSERT_LT(kept, r.changes.size()) << cut;
    ASSERT_EQ(j.value().validBytes + j.value().droppedBytes, cut);
    ASSERT_EQ(j.value().dropReason.empty(), j.value().droppedBytes == 0);
    if (kept == replayedFor) continue;
    replayedFor = kept;
    Annotation replayed(kPoints, kMaps);
    ASSERT_EQ(replayJournal(replayed, j.value()).value(), kept);
    ASSERT_EQ(annotation::fingerprint(replayed), r.stateAfter[kept]) << "cut at " << cut;
  }
  // One flipped byte in the middle.
  std::string damaged = bytes;
  damaged[bytes.size() / 2] = static_cast<char>(damaged[bytes.size() / 2] ^ 0x10);
  auto j = parseJournal(damaged.data(), damaged.size(), "a.journal");
  ASSERT_TRUE(j.ok());
  EXPECT_LT(j.value().changes.size(), r.changes.size());
  EXPECT_NE(j.value().dropReason.find("damaged"), std::string::npos) << j.value().dropReason;
  EXPECT_EQ(j.value().changes, std::vector<Change>(r.changes.begin(), r.changes.begin() + static_cast<std::ptrdiff_t>(j.value().changes.size())));
}

TEST(Journal, RefusesAnotherFileOrAnotherStartingState) {
  const test::TempDir dir;
  const std::string path = dir.path("a.journal");
  journaledSession(path, 100, 3);
  std::string bytes = test::readBytes(path);
  bytes[20] ^= 1;  // inside the header
  auto damaged = parseJournal(bytes.data(), bytes.size(), "a.journal");
  ASSERT_FALSE(damaged.ok());
  EXPECT_NE(damaged.error().describe().find("a.journal@byte 36"), std::string::npos) << damaged.error().describe();
  const std::string ply = "ply\nformat ascii 1.0\n";
  EXPECT_FALSE(parseJournal(ply.data(), ply.size(), "x.ply").ok());
  // The right journal on the wrong state: refused before anything changes.
  auto j = readJournal(path);
  ASSERT_TRUE(j.ok());
  Annotation other(kPoints, kMaps);
  ASSERT_TRUE(other.createGroup().ok());
  const std::uint64_t before = annotation::fingerprint(other);
  auto r = replayJournal(other, j.value());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("another saved state"), std::string::npos);
  EXPECT_EQ(annotation::fingerprint(other), before);
  Annotation smaller(kPoints - 1, kMaps);
  EXPECT_FALSE(replayJournal(smaller, j.value()).ok());
}

// The crash test: a process in the middle of a long random session is killed (SIGKILL,
// no chance to clean up); the journal it leaves replays to exactly the state after its last
// appended operation, found by running the same session again.
TEST(Journal, AKilledSessionIsRecoveredUpToItsLastOperation) {
  const test::TempDir dir;
  const std::string path = dir.path("killed.journal");
  constexpr std::uint32_t kSeed = 99;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    Annotation a(kPoints, kMaps);
    auto writer = JournalWriter::begin(path, journalBaseOf(a));
    if (!writer) ::_exit(3);
    a.subscribe([&](const ChangeNotice& n) {
    const Change& c = *n.change;
    const bool forward = n.forward;
      if (!writer.value().append(c, forward)) ::_exit(4);
    });
    Session session(kSeed);
    for (;;) session.step(a);  // until killed
  }
  // Kill it once it has journaled a good part of a megabyte, at no particular point of a write.
  struct stat st {};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((::stat(path.c_str(), &st) != 0 || st.st_size < 3'000'000) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the session ended by itself: " << status;
  auto j = readJournal(path);
  ASSERT_TRUE(j.ok()) << j.error().describe();
  Annotation recovered(kPoints, kMaps);
  auto n = replayJournal(recovered, j.value());
  ASSERT_TRUE(n.ok()) << n.error().describe();
  ASSERT_GT(n.value(), 100u);
  Annotation again(kPoints, kMaps);
  std::size_t changes = 0;
  again.subscribe([&](const ChangeNotice&) { ++changes; });
  Session session(kSeed);
  while (changes < n.value()) session.step(again);
  EXPECT_EQ(changes, n.value());
  EXPECT_EQ(annotation::fingerprint(recovered), annotation::fingerprint(again))
      << n.value() << " operations recovered, " << j.value().droppedBytes << " bytes dropped";
}

}  // namespace
}  // namespace pcan::io

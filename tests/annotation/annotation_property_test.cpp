// The property test of issue 5: a random session of 10 000 operations (every kind, refused ones
// included, undo and redo among them) keeps the invariants after every step; undoing all of it
// gives the initial state, redoing all the final one; and the changes it reported, replayed on a
// fresh annotation, give the final state too (what the journal relies on).
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <random>

#include "annotation/annotation.h"
#include "annotation/fingerprint.h"
#include "random_session.h"

namespace pcan::annotation {
namespace {

using test::kMaps;
using test::kPoints;
using test::Session;

// Every point in no group or an existing one, counts right, pixels sorted, unique and on the maps.
void expectInvariants(const Annotation& a, int step) {
  std::map<std::uint32_t, std::size_t> counts;
  for (std::uint32_t g : a.pointGroups()) {
    if (g == core::kNoGroup) continue;
    ASSERT_NE(a.group(g), nullptr) << "step " << step;
    ++counts[g];
  }
  for (const auto& [id, g] : a.groups()) {
    ASSERT_EQ(g.pointCount, counts[id]) << "step " << step << " group " << id;
    for (std::size_t i = 0; i < g.invalidPixels.size(); ++i) {
      const core::InvalidPixelRef& p = g.invalidPixels[i];
      ASSERT_TRUE(p.map < kMaps.size() && p.pixel < kMaps[p.map]) << "step " << step;
      if (i > 0) {
        ASSERT_TRUE(pixelBefore(g.invalidPixels[i - 1], p)) << "step " << step;
      }
    }
  }
}

TEST(AnnotationProperty, TenThousandRandomOperationsUndoAndRedoExactly) {
  Annotation a(kPoints, kMaps);
  const core::Labelling initial = a.toLabelling();
  std::vector<Change> journal;  // what a journal would write: forward changes only
  bool viewOnly = false;        // the last change heard made no undo step
  a.subscribe([&](const ChangeNotice& n) {
    journal.push_back(n.forward ? *n.change : inverted(*n.change));
    viewOnly = n.viewOnly;
  });
  Session session(20261215);
  int refused = 0;
  // The state before each step of the undo stack, kept in step with it, without the view flags
  // (undo keeps the groups shown and checked as they are).
  std::vector<std::uint64_t> beforeStep;
  std::size_t viewChanges = 0;
  for (int i = 0; i < 10000; ++i) {
    const core::Labelling before = a.toLabelling();
    const std::uint64_t print = editFingerprint(a);
    const std::size_t steps = a.undoSteps().size(), recorded = journal.size();
    const bool edit = session.step(a);
    expectInvariants(a, i);
    if (journal.size() == recorded) {  // refused or a no-op: nothing changed, no step
      ASSERT_TRUE(a.toLabelling() == before) << "step " << i;
      ASSERT_EQ(a.undoSteps().size(), steps) << "step " << i;
      ++refused;
      continue;
    }
    if (viewOnly) {  // shown or checked: the same edits, the same history
      ASSERT_EQ(editFingerprint(a), print) << "step " << i;
      ASSERT_EQ(a.undoSteps().size(), steps) << "step " << i;
      ++viewChanges;
      continue;
    }
    if (a.undoSteps().size() < steps) {
      ASSERT_EQ(editFingerprint(a), beforeStep.back()) << "step " << i << ": an undo";
      beforeStep.pop_back();
    } else {
      beforeStep.push_back(print);
    }
    if (!edit) continue;
    for (std::size_t p = 0; p < kPoints; ++p) {  // points of locked groups stayed
      const std::uint32_t was = before.pointGroup[p];
      const core::GroupRecord* g = was == core::kNoGroup ? nullptr : before.findGroup(was);
      if (g && g->isLocked) {
        ASSERT_EQ(a.pointGroups()[p], was) << "step " << i << " point " << p;
      }
    }
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(refused, 100);  // the session did try bad and locked operations
  EXPECT_GT(viewChanges, 50u);
  const core::Labelling final = a.toLabelling();
  const std::uint64_t finalEdits = editFingerprint(a);
  EXPECT_GT(final.groups.size(), 0u);
  Annotation replayed(kPoints, kMaps);
  for (const Change& c : journal) ASSERT_TRUE(replayed.applyChange(c).ok());
  EXPECT_TRUE(replayed.toLabelling() == final);
  // Undo all, through every state the session passed on its way (so every step's backward
  // application is checked, not only the end), then redo all through them again.
  ASSERT_EQ(beforeStep.size(), a.undoSteps().size());
  std::vector<std::uint64_t> afterStep;
  while (a.canUndo()) {
    afterStep.push_back(editFingerprint(a));
    ASSERT_TRUE(a.undo().ok());
    ASSERT_EQ(editFingerprint(a), beforeStep.back()) << beforeStep.size() << " steps from the start";
    beforeStep.pop_back();
  }
  EXPECT_TRUE(a.toLabelling() == initial);
  while (a.canRedo()) {
    ASSERT_TRUE(a.redo().ok());
    ASSERT_EQ(editFingerprint(a), afterStep.back());
    afterStep.pop_back();
  }
  EXPECT_EQ(editFingerprint(a), finalEdits);
}

}  // namespace
}  // namespace pcan::annotation

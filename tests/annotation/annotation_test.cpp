#include "annotation/annotation.h"
#include "annotation/groups_after.h"
#include "annotation/fingerprint.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "support/test_support.h"

namespace pcan::annotation {
namespace {

std::vector<std::uint32_t> range(std::uint32_t from, std::uint32_t to) { return test::idRange(from, to); }

TEST(Annotation, APointBelongsToOneGroupAndMovesWhenAddedElsewhere) {
  Annotation a(100, {});
  const std::uint32_t g1 = a.createGroup().value(), g2 = a.createGroup().value();
  EXPECT_EQ(a.group(g1)->attributes.name, "Group_1");
  const auto first = a.add(g1, range(0, 50)).value();
  EXPECT_EQ(first.added, 50u);
  const auto second = a.add(g2, range(40, 60)).value();
  EXPECT_EQ(second.added, 20u);
  EXPECT_EQ(a.group(g1)->pointCount, 40u);
  EXPECT_EQ(a.group(g2)->pointCount, 20u);
  EXPECT_EQ(a.pointsOf(g2), range(40, 60));
  EXPECT_EQ(a.pointGroups()[45], g2);
  // Again, with repeats and out of order: nothing new.
  const std::vector<std::uint32_t> again{59, 40, 40, 41};
  const auto third = a.add(g2, again).value();
  EXPECT_EQ(third.added, 0u);
  EXPECT_EQ(third.alreadyInGroup, 3u);
}

// createGroups in two halves (a window plans on a worker): the plan is the step createGroups
// makes, and it is refused once the annotation changed after it was planned.
TEST(Annotation, APlannedStepIsTheSameStepAndGoesStaleWithAnEdit) {
  Annotation made(200, {}), planned(200, {});
  for (Annotation* a : {&made, &planned}) {
    const std::uint32_t g = a->createGroup().value();
    ASSERT_TRUE(a->add(g, range(0, 60)).ok());
    const std::array<std::uint32_t, 1> one{g};
    ASSERT_TRUE(a->setLocked(one, true).ok());
  }
  std::vector<NewGroup> groups(2);
  groups[0].points = range(40, 120);  // 40..59 are locked
  groups[1].points = range(100, 180);  // 100..119 went to the first
  std::size_t refusedMade = 0, refusedPlanned = 0;
  const auto ids = made.createGroups(groups, "two", &refusedMade).value();
  const std::uint64_t at = planned.changeCount(), unplanned = fingerprint(planned);
  auto change = planned.planCreateGroups(groups, "two", &refusedPlanned);
  ASSERT_TRUE(change.ok());
  EXPECT_EQ(fingerprint(planned), unplanned) << "planning changed nothing";
  EXPECT_EQ(planned.changeCount(), at);
  EXPECT_EQ(createdBy(change.value()), ids);
  ASSERT_TRUE(planned.commitPlanned(change.value(), at).ok());
  EXPECT_EQ(refusedPlanned, refusedMade);
  EXPECT_EQ(refusedMade, 20u);
  EXPECT_EQ(fingerprint(planned), fingerprint(made));
  EXPECT_EQ(planned.undoSteps().back(), made.undoSteps().back());
  EXPECT_EQ(planned.group(ids[1])->pointCount, 60u);
  // Planned, then an edit: the plan no longer fits what is there and is refused, changing nothing.
  auto stale = planned.planCreateGroups(groups, "again");
  const std::uint64_t staleAt = planned.changeCount();
  ASSERT_TRUE(planned.undo().ok());
  const std::uint64_t now = fingerprint(planned);
  EXPECT_FALSE(planned.commitPlanned(std::move(stale).value(), staleAt).ok());
  EXPECT_EQ(fingerprint(planned), now);
}

// What a view prepares for a planned step: each point's group after it, as making it gives, and
// before it again for its undo.
TEST(Annotation, PointGroupsAfterAPlannedStepAreThoseMakingItGives) {
  Annotation a(300, {});
  const std::uint32_t g = a.createGroup().value();
  ASSERT_TRUE(a.add(g, range(0, 100)).ok());
  std::vector<NewGroup> groups(2);
  groups[0].points = range(50, 150);
  groups[1].points = range(140, 260);
  const std::vector<std::uint32_t> before(a.pointGroups().begin(), a.pointGroups().end());
  auto change = a.planCreateGroups(groups, "two");
  ASSERT_TRUE(change.ok());
  const core::Array<std::uint32_t> predicted = pointGroupsAfter(a.pointGroups(), change.value());
  ASSERT_TRUE(a.commitPlanned(change.value(), a.changeCount()).ok());
  ASSERT_EQ(predicted.size(), a.pointGroups().size());
  EXPECT_TRUE(std::equal(predicted.begin(), predicted.end(), a.pointGroups().begin()));
  EXPECT_NE(std::vector<std::uint32_t>(predicted.begin(), predicted.end()), before) << "the step moved points";
  const core::Array<std::uint32_t> undone = pointGroupsAfter(a.pointGroups(), inverted(a.undoSteps().back()));
  EXPECT_EQ(std::vector<std::uint32_t>(undone.begin(), undone.end()), before);
}

TEST(Annotation, LockedGroupsKeepTheirPointsAndRefuseChanges) {
  Annotation a(100, {});
  const std::uint32_t g1 = a.createGroup().value(), g2 = a.createGroup().value();
  ASSERT_TRUE(a.add(g1, range(0, 30)).ok());
  const std::array<std::uint32_t, 1> one{g1};
  ASSERT_TRUE(a.setLocked(one, true).ok());
  const auto r = a.add(g2, range(20, 40)).value();
  EXPECT_EQ(r.added, 10u);
  EXPECT_EQ(r.refusedLocked, 10u);
  EXPECT_EQ(a.group(g1)->pointCount, 30u);
  const std::size_t steps = a.undoSteps().size();
  EXPECT_FALSE(a.add(g1, range(50, 60)).ok());  // a locked group takes nothing
  EXPECT_FALSE(a.remove(g1, range(0, 5)).ok());
  EXPECT_FALSE(a.deleteGroup(g1).ok());
  EXPECT_EQ(a.undoSteps().size(), steps);  // refused: no step
  EXPECT_EQ(a.clearAll().value(), 1u);     // the locked one stays
  EXPECT_EQ(a.groups().size(), 1u);
  EXPECT_EQ(a.group(g1)->pointCount, 30u);
}

TEST(Annotation, InvalidPixelsAreExemptAndCheckedAgainstTheMaps) {
  Annotation a(10, {6, 4});
  const std::uint32_t g1 = a.createGroup().value(), g2 = a.createGroup().value();
  const std::vector<core::InvalidPixelRef> pixels{{0, 5}, {1, 3}, {0, 1}};
  EXPECT_EQ(a.add(g1, {}, pixels).value().pixelsAdded, 3u);
  EXPECT_EQ(a.add(g2, {}, pixels).value().pixelsAdded, 3u);  // the same pixels in two groups
  EXPECT_EQ(a.group(g1)->invalidPixels, (std::vector<core::InvalidPixelRef>{{0, 1}, {0, 5}, {1, 3}}));
  const std::vector<core::InvalidPixelRef> bad{{1, 4}};
  const auto r = a.add(g1, {}, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("pixel 4 of map 1"), std::string::npos);
  const std::vector<core::InvalidPixelRef> some{{0, 5}, {0, 2}};
  EXPECT_EQ(a.remove(g1, {}, some).value(), 1u);
  EXPECT_EQ(a.group(g1)->invalidPixels.size(), 2u);
}

TEST(Annotation, UnionMakesANewGroupNamingTheSourcesLabels) {
  Annotation a(100, {4});
  const std::uint32_t g1 = a.createGroup().value(), g2 = a.createGroup().value(), g3 = a.createGroup().value();
  ASSERT_TRUE(a.add(g1, range(0, 10), std::vector<core::InvalidPixelRef>{{0, 1}}).ok());
  ASSERT_TRUE(a.add(g2, range(10, 25), std::vector<core::InvalidPixelRef>{{0, 1}, {0, 2}}).ok());
  ASSERT_TRUE(a.setLabel(std::vector<std::uint32_t>{g1}, "table").ok());
  ASSERT_TRUE(a.setLabel(std::vector<std::uint32_t>{g2}, "chair").ok());
  const std::array<std::uint32_t, 1> alone{g1};
  EXPECT_FALSE(a.unite(alone).ok());
  const std::uint32_t u = a.unite(std::vector<std::uint32_t>{g1, g2}).value();
  EXPECT_EQ(a.group(u)->attributes.label, "chair + table");
  EXPECT_EQ(a.group(u)->pointCount, 25u);
  EXPECT_EQ(a.group(u)->invalidPixels.size(), 2u);
  EXPECT_FALSE(a.group(u)->attributes.primitive);
  EXPECT_EQ(a.group(g1), nullptr);
  EXPECT_EQ(a.group(g2), nullptr);
  ASSERT_TRUE(a.setLocked(std::vector<std::uint32_t>{g3}, true).ok());
  EXPECT_FALSE(a.unite(std::vector<std::uint32_t>{u, g3}).ok());  // a locked source
  ASSERT_TRUE(a.undo().ok());  // the lock
  ASSERT_TRUE(a.undo().ok());  // the union
  EXPECT_EQ(a.group(g1)->pointCount, 10u);
  EXPECT_EQ(a.group(u), nullptr);
  EXPECT_EQ(a.labelsInUse(), (std::vector<std::string>{"chair", "table"}));
}

TEST(Annotation, BadInputChangesNothing) {
  Annotation a(10, {});
  const std::uint32_t g = a.createGroup().value();
  const auto r = a.add(g, std::vector<std::uint32_t>{3, 10});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("point 10 does not exist (the dataset has 10)"), std::string::npos);
  EXPECT_EQ(a.group(g)->pointCount, 0u);
  EXPECT_FALSE(a.add(g + 1, range(0, 2)).ok());
  EXPECT_FALSE(a.rename(g, "").ok());
  EXPECT_EQ(a.undoSteps().size(), 1u);  // the creation only
  // An import of another dataset's annotation is refused and leaves this one as it was.
  core::Labelling other;
  other.pointGroup.resize(11);
  std::fill(other.pointGroup.begin(), other.pointGroup.end(), core::kNoGroup);
  ASSERT_FALSE(a.replaceAll(other).ok());
  EXPECT_NE(a.group(g), nullptr);
}

TEST(Annotation, UndoRedoAndListeners) {
  Annotation a(20, {});
  std::vector<ChangeNotice> heard;
  const std::size_t token = a.subscribe([&](const ChangeNotice& n) { heard.push_back(n); });
  const std::uint32_t g = a.createGroup().value();
  ASSERT_TRUE(a.add(g, range(0, 5)).ok());
  ASSERT_EQ(heard.size(), 2u);
  EXPECT_TRUE(heard[1].membership);
  EXPECT_EQ(heard[1].groups, std::vector<std::uint32_t>{g});
  ASSERT_TRUE(a.undo().ok());
  EXPECT_TRUE(heard.back().undo);
  EXPECT_EQ(a.group(g)->pointCount, 0u);
  ASSERT_TRUE(a.redo().ok());
  EXPECT_EQ(a.group(g)->pointCount, 5u);
  ASSERT_TRUE(a.undo().ok());
  ASSERT_TRUE(a.rename(g, "floor").ok());  // a new step ends the redo branch
  EXPECT_FALSE(a.canRedo());
  EXPECT_FALSE(a.redo().ok());
  a.unsubscribe(token);
  ASSERT_TRUE(a.undo().ok());
  ASSERT_TRUE(a.undo().ok());
  EXPECT_TRUE(a.groups().empty());
  EXPECT_FALSE(a.undo().ok());
  EXPECT_EQ(heard.size(), 6u);  // nothing after unsubscribing
}

// What a view needs to re-upload only what changed: the points whose group changed, for every
// edit, undo and redo (issue 13).
TEST(Annotation, NoticesNameThePointsThatChangedGroup) {
  Annotation a(100, {});
  std::vector<std::uint32_t> changed;
  std::vector<bool> forward;
  a.subscribe([&](const ChangeNotice& n) {
    changed.assign(n.points().begin(), n.points().end());
    std::sort(changed.begin(), changed.end());
    forward.push_back(n.forward);
  });
  const std::uint32_t g = a.createGroup().value();
  EXPECT_TRUE(changed.empty());
  ASSERT_TRUE(a.add(g, range(10, 20)).ok());
  EXPECT_EQ(changed, range(10, 20));
  ASSERT_TRUE(a.add(g, range(15, 30)).ok());
  EXPECT_EQ(changed, range(20, 30)) << "only those that were not in it";
  ASSERT_TRUE(a.undo().ok());
  EXPECT_EQ(changed, range(20, 30));
  EXPECT_FALSE(forward.back());
  ASSERT_TRUE(a.redo().ok());
  EXPECT_EQ(changed, range(20, 30));
  EXPECT_TRUE(forward.back());
  ASSERT_TRUE(a.deleteGroup(g).ok());
  EXPECT_EQ(changed, range(10, 30));
}

// One action of a person, one undo step, however many groups it touches (issue 13).
TEST(Annotation, EditingSeveralGroupsAtOnceIsOneStep) {
  Annotation a(30, {});
  std::vector<std::uint32_t> ids;
  for (std::uint32_t k = 0; k < 3; ++k) {
    ids.push_back(a.createGroup().value());
    ASSERT_TRUE(a.add(ids.back(), range(10 * k, 10 * k + 10)).ok());
  }
  const std::uint64_t start = editFingerprint(a);
  const std::size_t steps = a.undoSteps().size();
  ASSERT_TRUE(a.setLabel(ids, "chair").ok());
  ASSERT_TRUE(a.setColour(ids, core::Rgb8{1, 2, 3}).ok());
  ASSERT_TRUE(a.setLocked(ids, true).ok());
  ASSERT_TRUE(a.setLocked(ids, false).ok());
  EXPECT_EQ(a.undoSteps().size(), steps + 4);
  // A delete with a locked or missing group among them deletes none.
  ASSERT_TRUE(a.setLocked(std::vector<std::uint32_t>{ids[1]}, true).ok());
  EXPECT_FALSE(a.deleteGroups(ids).ok());
  EXPECT_FALSE(a.deleteGroups(std::vector<std::uint32_t>{ids[0], 999}).ok());
  EXPECT_EQ(a.groups().size(), 3u);
  ASSERT_TRUE(a.setLocked(std::vector<std::uint32_t>{ids[1]}, false).ok());
  ASSERT_TRUE(a.deleteGroups(ids).ok());
  EXPECT_TRUE(a.groups().empty());
  EXPECT_EQ(a.undoSteps().size(), steps + 7);
  ASSERT_TRUE(a.undo().ok());
  EXPECT_EQ(a.groups().size(), 3u) << "one undo brings all three back";
  for (int i = 0; i < 6; ++i) ASSERT_TRUE(a.undo().ok());
  EXPECT_EQ(editFingerprint(a), start);
}

// Showing, hiding and checking groups is view state: no undo step, and an undo of an edit keeps
// the groups shown as they are now.
TEST(Annotation, ViewStateIsNotUndoneAndMakesNoStep) {
  Annotation a(10, {});
  const std::uint32_t g = a.createGroup().value();
  ASSERT_TRUE(a.setLabel(std::vector<std::uint32_t>{g}, "wall").ok());
  const std::size_t steps = a.undoSteps().size();
  ASSERT_TRUE(a.setVisible(std::vector<std::uint32_t>{g}, false).ok());
  ASSERT_TRUE(a.setSelected(std::vector<std::uint32_t>{g}, true).ok());
  EXPECT_EQ(a.undoSteps().size(), steps);
  ASSERT_TRUE(a.undo().ok());  // the label
  EXPECT_EQ(a.group(g)->attributes.label, "");
  EXPECT_FALSE(a.group(g)->attributes.visible);
  EXPECT_TRUE(a.group(g)->attributes.selected);
  ASSERT_TRUE(a.redo().ok());
  EXPECT_EQ(a.group(g)->attributes.label, "wall");
  EXPECT_FALSE(a.group(g)->attributes.visible);
}

// Defect 4: a copy of an annotation carried the original's listeners (and its journal sink).
TEST(Annotation, ACopyHearsNothingOfTheOriginalsListeners) {
  Annotation a(10, {});
  int heard = 0;
  a.subscribe([&](const ChangeNotice&) { ++heard; });
  Annotation copy = a;
  ASSERT_TRUE(copy.createGroup().ok());
  EXPECT_EQ(heard, 0);
  ASSERT_TRUE(a.createGroup().ok());
  EXPECT_EQ(heard, 1);
}

TEST(Annotation, LabellingRoundTripAndIdsAreNotReused) {
  Annotation a(50, {8});
  const std::uint32_t g1 = a.createGroup().value();
  const std::uint32_t g2 = a.createGroup().value();
  ASSERT_TRUE(a.add(g1, range(0, 20), std::vector<core::InvalidPixelRef>{{0, 7}}).ok());
  ASSERT_TRUE(a.add(g2, range(30, 35)).ok());
  core::Primitive plane;
  plane.parameters = {0, 0, 1, -2.5};
  ASSERT_TRUE(a.setPrimitive(g2, plane).ok());
  const auto back = Annotation::fromLabelling(a.toLabelling(), 50, {8});
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(back.value() == a);
  EXPECT_FALSE(back.value().canUndo());
  Annotation b = back.value();
  EXPECT_EQ(b.createGroup().value(), 3u);  // after the largest id loaded
  EXPECT_FALSE(Annotation::fromLabelling(a.toLabelling(), 49, {8}).ok());
}

TEST(Annotation, HistoryDropsTheOldestStepsBeyondItsLimit) {
  Annotation a(1000, {});
  a.setHistoryLimit(4 * 12 * 1000);
  const std::uint32_t g1 = a.createGroup().value(), g2 = a.createGroup().value();
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(a.add(i % 2 ? g1 : g2, range(0, 1000)).ok());
  EXPECT_LE(a.undoSteps().size(), 4u);
  EXPECT_GE(a.undoSteps().size(), 2u);
}

TEST(Annotation, ForeignChangesMustFitTheState) {
  Annotation a(10, {});
  Annotation b(10, {});
  std::vector<Change> recorded;
  a.subscribe([&](const ChangeNotice& n) {
    const Change& c = *n.change;
    const bool forward = n.forward;
    ASSERT_TRUE(forward);
    recorded.push_back(c);
  });
  const std::uint32_t g = a.createGroup().value();
  ASSERT_TRUE(a.add(g, range(2, 6)).ok());
  ASSERT_EQ(recorded.size(), 2u);
  EXPECT_FALSE(b.applyChange(recorded[1]).ok());  // its group does not exist yet
  ASSERT_TRUE(b.applyChange(recorded[0]).ok());
  ASSERT_TRUE(b.applyChange(recorded[1]).ok());
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(b.applyChange(recorded[1]).ok());  // applied already
}

// A segmentation's result: many groups in one step, points taken from unlocked groups only.
TEST(Annotation, CreateGroupsIsOneStepAndRespectsLocks) {
  Annotation a(100, {});
  const std::uint32_t locked = a.createGroup().value();
  ASSERT_TRUE(a.add(locked, range(0, 10)).ok());
  ASSERT_TRUE(a.setLocked(std::vector<std::uint32_t>{locked}, true).ok());
  std::vector<NewGroup> planes(2);
  planes[0].attributes.name = "Plane_1";
  planes[0].points = range(5, 40);
  planes[1].attributes.name = "Plane_2";
  planes[1].points = range(30, 60);  // 30-39 claimed by the first already
  std::size_t refused = 0;
  const std::size_t steps = a.undoSteps().size();
  const auto ids = a.createGroups(planes, "segment planes", &refused);
  ASSERT_TRUE(ids.ok());
  EXPECT_EQ(refused, 5u);
  EXPECT_EQ(a.group(ids.value()[0])->pointCount, 30u);
  EXPECT_EQ(a.group(ids.value()[1])->pointCount, 20u);
  EXPECT_EQ(a.undoSteps().size(), steps + 1);
  ASSERT_TRUE(a.undo().ok());
  EXPECT_EQ(a.groups().size(), 1u);
  EXPECT_EQ(a.group(locked)->pointCount, 10u);
}

}  // namespace
}  // namespace pcan::annotation

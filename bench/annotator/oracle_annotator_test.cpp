// The oracle annotator's own tests (issue 18), on a tiny simulated room: its counts of a known
// plan are a hand count, what it previews is not counted and leaves the document as it was, a
// tool the set lacks is refused, selecting the truth point by point costs a click a point (no
// action takes a list of points), and a run is deterministic.
#include "annotator/oracle_annotator.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "annotator/simulated_room.h"
#include "support/test_support.h"

namespace pcan::annotator {
namespace {

SimulatedRoom tinyRoom(const test::TempDir& dir) {
  RoomSettings s;
  s.seed = 1;
  s.scans = 2;
  s.rows = 80;
  s.cols = 160;
  s.smallestObject = 30;
  s.folder = dir.path("room");
  auto r = openSimulatedRoom(s);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
  return std::move(r.value());
}

const TrueObject& named(const SimulatedRoom& room, const std::string& name) {
  for (const TrueObject& o : room.objects)
    if (o.name == name) return o;
  ADD_FAILURE() << "no object " << name;
  return room.objects.front();
}

TEST(OracleRoom, EveryPointOfAnObjectIsItsAndTheLargestComeFirst) {
  const test::TempDir dir;
  const SimulatedRoom room = tinyRoom(dir);
  ASSERT_GT(room.objects.size(), 5u);
  EXPECT_EQ(named(room, "floor").className, "floor");
  for (std::size_t k = 1; k < room.objects.size(); ++k)
    EXPECT_GE(room.objects[k - 1].points.size(), room.objects[k].points.size());
  for (std::size_t k = 0; k < room.objects.size(); ++k)
    for (std::uint32_t i : room.objects[k].points) ASSERT_EQ(room.objectOfPoint[i], static_cast<std::int32_t>(k));
}

TEST(AnnotatorTools, CountsAKnownPlanAsAHandCountDoes) {
  const test::TempDir dir;
  SimulatedRoom room = tinyRoom(dir);
  AnnotatorTools tools(*room.document, ToolSet::Everything);
  const TrueObject& floor = named(room, "floor");
  Action click;
  click.kind = ActionKind::OneClick;
  click.oneClick = document::OneClick::SmoothSurface;
  click.point = floor.points[floor.points.size() / 2];
  // Previews: neither counted nor left behind.
  auto seen = tools.preview(click);
  ASSERT_TRUE(seen.ok()) << seen.error().describe();
  EXPECT_FALSE(seen.value().empty());
  EXPECT_TRUE(tools.selection().empty());
  EXPECT_EQ(tools.actions(), 0);
  // The plan: one-click the floor, label it; a rectangle and a lasso from one view (one camera
  // move), a rectangle from another (a second); label. 2 + 1 + 4 + 1 = 8 by hand.
  ASSERT_TRUE(tools.perform(click).ok());
  EXPECT_EQ(tools.selection(), seen.value());
  Action label;
  label.kind = ActionKind::Label;
  label.label = "floor";
  ASSERT_TRUE(tools.perform(label).ok());
  EXPECT_TRUE(tools.selection().empty());
  const auto viewA = selection::Camera::lookingAt({0, 0, 1.5}, {2, 0, 1}, 90, 400, 300);
  const auto viewB = selection::Camera::lookingAt({0, 0, 1.5}, {-2, 0, 1}, 90, 400, 300);
  Action rect;
  rect.kind = ActionKind::Rectangle;
  rect.camera = viewA;
  rect.outline = {{100, 80}, {300, 220}};
  ASSERT_TRUE(tools.perform(rect).ok());
  Action lasso = rect;
  lasso.kind = ActionKind::Lasso;
  lasso.outline = {{100, 80}, {300, 80}, {200, 220}};
  ASSERT_TRUE(tools.perform(lasso).ok());
  rect.camera = viewB;
  ASSERT_TRUE(tools.perform(rect).ok());
  label.label = "wall";
  ASSERT_TRUE(tools.perform(label).ok());
  const auto& c = tools.counts();
  EXPECT_EQ(c[static_cast<std::size_t>(ActionKind::OneClick)], 1);
  EXPECT_EQ(c[static_cast<std::size_t>(ActionKind::Rectangle)], 2);
  EXPECT_EQ(c[static_cast<std::size_t>(ActionKind::Lasso)], 1);
  EXPECT_EQ(c[static_cast<std::size_t>(ActionKind::CameraMove)], 2);
  EXPECT_EQ(c[static_cast<std::size_t>(ActionKind::Label)], 2);
  EXPECT_EQ(tools.actions(), 8);
  EXPECT_EQ(room.document->annotation().groups().size(), 2u);
}

TEST(AnnotatorTools, TheThesisSetHasNoOneClickAndNamesGroupsByHand) {
  const test::TempDir dir;
  SimulatedRoom room = tinyRoom(dir);
  AnnotatorTools tools(*room.document, ToolSet::Thesis);
  const TrueObject& floor = named(room, "floor");
  Action click;
  click.kind = ActionKind::OneClick;
  click.point = floor.points.front();
  EXPECT_FALSE(tools.perform(click).ok());
  EXPECT_FALSE(tools.preview(click).ok());
  click.kind = ActionKind::PointClick;
  ASSERT_TRUE(tools.perform(click).ok());
  Action label;
  label.kind = ActionKind::Label;
  label.label = "floor";
  EXPECT_FALSE(tools.perform(label).ok());  // no label keys
  label.kind = ActionKind::NameGroup;
  ASSERT_TRUE(tools.perform(label).ok());
  EXPECT_EQ(tools.actions(), 3);  // a click, a new group, its label typed
  Action undo;
  undo.kind = ActionKind::Undo;
  ASSERT_TRUE(tools.perform(undo).ok());
  EXPECT_TRUE(room.document->annotation().groups().empty());
  EXPECT_FALSE(tools.perform(undo).ok());  // nothing left to undo: refused, not counted
  EXPECT_EQ(tools.actions(), 4);
}

// Whoever knows the truth can select exactly an object only the way a person could: point by
// point, a counted click each (no action takes a list of points).
TEST(AnnotatorTools, SelectingTheTruthPointByPointCostsAClickAPoint) {
  const test::TempDir dir;
  SimulatedRoom room = tinyRoom(dir);
  AnnotatorTools tools(*room.document, ToolSet::Everything);
  const TrueObject& object = room.objects.back();  // the smallest kept
  for (std::uint32_t i : object.points) {
    Action click;
    click.kind = ActionKind::PointClick;
    click.point = i;
    ASSERT_TRUE(tools.perform(click).ok());
  }
  EXPECT_EQ(tools.selection(), object.points);
  EXPECT_EQ(tools.actions(), static_cast<int>(object.points.size()));
}

TEST(OracleAnnotator, IsDeterministicAndLabelsEveryObject) {
  const test::TempDir dir;
  std::vector<RoomRecord> runs;
  for (int run = 0; run < 2; ++run) {
    SimulatedRoom room = tinyRoom(dir);
    room.objects.resize(std::min<std::size_t>(room.objects.size(), 6));
    AnnotatorTools tools(*room.document, ToolSet::WithoutSegmentation);  // lassos: camera moves too
    auto r = annotateRoom(room, tools);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r.value().totalActions(), tools.actions());  // every counted action in the record, camera moves too
    runs.push_back(std::move(r.value()));
    EXPECT_EQ(room.document->annotation().groups().size(), room.objects.size());
  }
  ASSERT_EQ(runs[0].objects.size(), runs[1].objects.size());
  for (std::size_t k = 0; k < runs[0].objects.size(); ++k) {
    EXPECT_EQ(runs[0].objects[k].actions, runs[1].objects[k].actions) << runs[0].objects[k].name;
    EXPECT_EQ(runs[0].objects[k].finalIou, runs[1].objects[k].finalIou);
    EXPECT_GT(runs[0].objects[k].finalIou, 0.5) << runs[0].objects[k].name;
  }
  EXPECT_EQ(runs[0].curve, runs[1].curve);
  EXPECT_EQ(runs[0].totalActions(), runs[0].curve.back().first);
}

}  // namespace
}  // namespace pcan::annotator

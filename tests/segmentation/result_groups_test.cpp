// Segmentation results in the annotation: detection takes only unlabelled points by default,
// locked points stay, no group is ever made empty, and an accepted fit keeps the user's label.
#include "segmentation/result_groups.h"

#include <gtest/gtest.h>

#include "support/test_support.h"

namespace pcan::segmentation {
namespace {

std::vector<std::uint32_t> range(std::uint32_t from, std::uint32_t to) { return test::idRange(from, to); }

DetectedPlane plane(std::vector<std::uint32_t> inliers) {
  DetectedPlane p;
  p.normal = Eigen::Vector3d::UnitZ();
  p.inliers = std::move(inliers);
  return p;
}

// 100 points: 0-19 labelled "floor", 20-39 locked, 40-59 an unlabelled group, the rest in none.
struct Labelled {
  annotation::Annotation a{100, {}};
  std::uint32_t floor = 0, locked = 0, loose = 0;
  Labelled() {
    floor = a.createGroup().value();
    EXPECT_TRUE(a.add(floor, range(0, 20)).ok());
    const std::array<std::uint32_t, 1> f{floor};
    EXPECT_TRUE(a.setLabel(f, "floor").ok());
    locked = a.createGroup().value();
    EXPECT_TRUE(a.add(locked, range(20, 40)).ok());
    const std::array<std::uint32_t, 1> l{locked};
    EXPECT_TRUE(a.setLocked(l, true).ok());
    loose = a.createGroup().value();
    EXPECT_TRUE(a.add(loose, range(40, 60)).ok());
  }
};

TEST(ResultGroups, TheDefaultScopeIsThePointsNobodyLabelled) {
  const Labelled l;
  const auto scope = [&](SegmentScope s) {
    const core::Array<std::uint32_t> ids = pointsInScope(l.a, s);
    return std::vector<std::uint32_t>(ids.begin(), ids.end());
  };
  EXPECT_EQ(scope(SegmentScope::Unlabelled), range(40, 100));
  std::vector<std::uint32_t> unlocked = range(0, 20);
  for (std::uint32_t i = 40; i < 100; ++i) unlocked.push_back(i);
  EXPECT_EQ(scope(SegmentScope::AllButLocked), unlocked);
  EXPECT_EQ(scope(SegmentScope::All), range(0, 100));
}

TEST(ResultGroups, PlanesOfLockedPointsAreNotMadeGroups) {
  Labelled l;
  PlaneDetection d;
  d.planes = {plane(range(20, 40)), plane(range(30, 70)), plane(range(70, 80)), plane(range(45, 60))};
  auto made = addPlaneGroups(l.a, d);
  ASSERT_TRUE(made.ok()) << made.error().describe();
  EXPECT_EQ(made.value().droppedPlanes, 2u);  // the first: all locked; the last: all in the second
  EXPECT_EQ(made.value().refusedLocked, 20u + 10u);
  ASSERT_EQ(made.value().groups.size(), 2u);
  EXPECT_EQ(made.value().planes, (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(l.a.pointsOf(made.value().groups[0]), range(40, 70));
  EXPECT_EQ(l.a.group(made.value().groups[0])->attributes.name, "Plane_1");
  EXPECT_EQ(l.a.pointsOf(l.locked), range(20, 40));
  EXPECT_EQ(made.value().emptied, std::vector<std::uint32_t>{l.loose});  // said, not hidden
  for (const auto& [id, g] : l.a.groups()) {
    if (id != l.loose) {
      EXPECT_GT(g.pointCount, 0u) << g.attributes.name;
    }
  }
  ASSERT_TRUE(l.a.undo().ok());  // one step
  EXPECT_EQ(l.a.pointsOf(l.loose), range(40, 60));
}

FitReport fitOf(core::PrimitiveType type, std::vector<std::uint32_t> inliers) {
  FitReport r;
  ShapeFit f;
  f.type = type;
  f.found = true;
  f.primitive.type = type;
  f.inliers = std::move(inliers);
  r.fits.push_back(f);
  return r;
}

TEST(ResultGroups, AnAcceptedFitOfLabelledPointsKeepsTheirLabel) {
  Labelled l;
  auto id = acceptFit(l.a, fitOf(core::PrimitiveType::Cylinder, range(5, 15)), core::PrimitiveType::Cylinder);
  ASSERT_TRUE(id.ok()) << id.error().describe();
  EXPECT_EQ(l.a.group(id.value())->attributes.name, "Cylinder_1");
  EXPECT_EQ(l.a.group(id.value())->attributes.label, "floor");
  // Points of several labels (or none) give an unlabelled group.
  id = acceptFit(l.a, fitOf(core::PrimitiveType::Cylinder, range(15, 45)), core::PrimitiveType::Cylinder);
  ASSERT_TRUE(id.ok());
  EXPECT_EQ(l.a.group(id.value())->attributes.name, "Cylinder_2");
  EXPECT_EQ(l.a.group(id.value())->attributes.label, "");
}

TEST(ResultGroups, AFitOfOnlyLockedPointsIsRefused) {
  Labelled l;
  const core::Labelling before = l.a.toLabelling();
  std::size_t refused = 0;
  auto id = acceptFit(l.a, fitOf(core::PrimitiveType::Sphere, range(20, 40)), core::PrimitiveType::Sphere, &refused);
  EXPECT_FALSE(id.ok());
  EXPECT_EQ(refused, 20u);
  EXPECT_TRUE(l.a.toLabelling() == before);
  EXPECT_FALSE(acceptFitInPlace(l.a, l.locked, fitOf(core::PrimitiveType::Sphere, range(20, 40)),
                                core::PrimitiveType::Sphere)
                   .ok());
  EXPECT_TRUE(l.a.toLabelling() == before);
}

TEST(ResultGroups, AFitAcceptedInPlaceKeepsNameLabelAndPoints) {
  Labelled l;
  ASSERT_TRUE(acceptFitInPlace(l.a, l.floor, fitOf(core::PrimitiveType::Plane, range(0, 18)), core::PrimitiveType::Plane)
                  .ok());
  const annotation::Group* g = l.a.group(l.floor);
  EXPECT_EQ(g->attributes.label, "floor");
  EXPECT_EQ(l.a.pointsOf(l.floor), range(0, 20));
  ASSERT_TRUE(g->attributes.primitive);
  EXPECT_EQ(g->attributes.primitive->type, core::PrimitiveType::Plane);
  ASSERT_TRUE(l.a.undo().ok());
  EXPECT_FALSE(l.a.group(l.floor)->attributes.primitive);
}

}  // namespace
}  // namespace pcan::segmentation

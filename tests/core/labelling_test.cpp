#include "core/labelling.h"

#include <gtest/gtest.h>

namespace pcan::core {
namespace {

Labelling twoGroups() {
  Labelling l;
  GroupRecord a;
  a.id = 1;
  a.name = "Group_1";
  GroupRecord b;
  b.id = 7;
  b.invalidPixels = {{0, 5}};
  l.groups = {a, b};
  l.pointGroup = {1, kNoGroup, 7, 7};
  return l;
}

TEST(Labelling, ValidAcceptsConsistentState) {
  EXPECT_TRUE(twoGroups().validate(4, {10}).ok());
}

TEST(Labelling, RejectsPointInUnknownGroup) {
  auto l = twoGroups();
  l.pointGroup[1] = 3;
  const auto s = l.validate(4, {10});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "point 1 is in group 3, which does not exist");
}

TEST(Labelling, RejectsDuplicateGroupId) {
  auto l = twoGroups();
  l.groups[1].id = 1;
  EXPECT_FALSE(l.validate(4, {10}).ok());
}

TEST(Labelling, RejectsInvalidPixelOutsideItsMap) {
  auto l = twoGroups();
  EXPECT_FALSE(l.validate(4, {5}).ok());
  EXPECT_FALSE(l.validate(4, {}).ok());
}

TEST(Labelling, RejectsWrongPointCount) {
  EXPECT_FALSE(twoGroups().validate(5, {10}).ok());
}

}  // namespace
}  // namespace pcan::core

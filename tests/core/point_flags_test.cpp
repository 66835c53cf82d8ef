#include "core/point_flags.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace pcan::core {
namespace {

TEST(PointFlags, StartClearAndComeBackClearToTheNextUse) {
  const std::vector<std::uint32_t> ids{0, 63, 64, 999};
  {
    ScopedPointFlags flags(1000);
    for (std::uint32_t i : ids) EXPECT_TRUE(flags->take(i));
    for (std::uint32_t i : ids) EXPECT_FALSE(flags->take(i)) << i;
    EXPECT_TRUE(flags->test(63));
    EXPECT_FALSE(flags->test(62));
    EXPECT_FALSE(flags->test(65));
    flags->reset(ids);
  }
  ScopedPointFlags again(2000);  // grown: the old bits and the new ones clear
  for (std::uint32_t i = 0; i < 2000; ++i) ASSERT_FALSE(again->test(i)) << i;
}

TEST(PointFlags, ANestedUseOnOneThreadGetsFlagsOfItsOwn) {
  ScopedPointFlags outer(100);
  outer->set(5);
  {
    ScopedPointFlags inner(100);
    EXPECT_FALSE(inner->test(5));
    inner->set(7);
    EXPECT_FALSE(outer->test(7));
    inner->reset(7);
  }
  EXPECT_TRUE(outer->test(5));
  outer->reset(5);
}

// The window runs each click on a new thread: the bitmap a thread gave back is the next thread's,
// not new pages a click.
TEST(PointFlags, ABitmapGivenBackServesTheNextThread) {
  const PointFlags* first = nullptr;
  const PointFlags* second = nullptr;
  std::thread([&] {
    ScopedPointFlags flags(5000);
    first = &*flags;
    flags->set(4999);
    flags->reset(4999);
  }).join();
  std::thread([&] {
    ScopedPointFlags flags(4000);  // no larger than the one in the pool
    second = &*flags;
    for (std::uint32_t i = 0; i < 5000; ++i) ASSERT_FALSE(flags->test(i)) << i;
  }).join();
  EXPECT_EQ(first, second);
}

// Prepared ahead: the pool then holds that many, and the scopes take those, all clear.
TEST(PointFlags, PreparedBitmapsAreTheOnesTakenLater) {
  preparePointFlags(3000, 2);
  const std::size_t pooled = pooledPointFlags();
  ASSERT_GE(pooled, 2u);
  {
    ScopedPointFlags outer(3000), inner(3000);
    EXPECT_EQ(pooledPointFlags(), pooled - 2);
    EXPECT_NE(&*outer, &*inner);
    for (std::uint32_t i = 0; i < 3000; ++i) {
      ASSERT_FALSE(outer->test(i));
      ASSERT_FALSE(inner->test(i));
    }
  }
  preparePointFlags(3000, pooled + 1);  // one more than the pool holds: made and pooled
  EXPECT_EQ(pooledPointFlags(), pooled + 1);
}

TEST(PointFlags, DrainGivesTheSetPointsOfARangeInOrderAndClearsThem) {
  ScopedPointFlags flags(300);
  for (std::uint32_t i : {250u, 3u, 64u, 63u, 128u, 10u}) flags->set(i);
  std::vector<std::uint32_t> out(6);
  ASSERT_EQ(flags->drain(10, 128, out.data()), 4u);  // 3 and 250 lie outside
  EXPECT_EQ(std::vector<std::uint32_t>(out.begin(), out.begin() + 4), (std::vector<std::uint32_t>{10, 63, 64, 128}));
  for (std::uint32_t i : {10u, 63u, 64u, 128u}) EXPECT_FALSE(flags->test(i)) << i;
  EXPECT_TRUE(flags->test(3));
  EXPECT_TRUE(flags->test(250));
  flags->reset(std::vector<std::uint32_t>{3, 250});
}

}  // namespace
}  // namespace pcan::core

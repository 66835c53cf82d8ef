// Result (core/error.h): error() on success is defined (issue 13, defect 5: it dereferenced an
// empty optional), and value() on an error throws rather than reading garbage.
#include <gtest/gtest.h>

#include <variant>

#include "core/error.h"

namespace pcan::core {
namespace {

TEST(Result, ErrorOnSuccessSaysThereIsNone) {
  const Status ok;
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.error().message, "no error: the operation succeeded");
  const Result<int> value = 3;
  EXPECT_EQ(value.error().describe(), "no error: the operation succeeded");
  const Result<int> failed = makeError(ErrorCode::Malformed, "bad", "a.ply");
  EXPECT_EQ(failed.error().describe(), "a.ply: bad");
  EXPECT_THROW((void)failed.value(), std::bad_variant_access);
}

}  // namespace
}  // namespace pcan::core

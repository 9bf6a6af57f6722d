// The error channel: Result, the propagation macros, and the quoting of client values.
#include "seekd/core/status.hpp"

#include <gtest/gtest.h>

#include <map>
#include <memory>

namespace seekd {
namespace {

Result<int> Half(int n) {
  if (n % 2 != 0) return Status::InvalidArgument(std::to_string(n) + " is odd");
  return n / 2;
}

Result<int> Quarter(int n) {
  SEEKD_ASSIGN_OR_RETURN(const int half, Half(n));
  SEEKD_ASSIGN_OR_RETURN(int quarter, Half(half));  // two in one scope: distinct temporaries
  return quarter;
}

Status CheckEven(int n) {
  SEEKD_RETURN_IF_ERROR(Half(n).status());
  return Status::Ok();
}

TEST(StatusTest, AssignOrReturnPassesTheFirstFailureOn) {
  EXPECT_EQ(*Quarter(12), 3);
  EXPECT_EQ(Quarter(6).status().message(), "3 is odd");
  EXPECT_EQ(Quarter(5).status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(CheckEven(4).ok());
  EXPECT_EQ(CheckEven(3).ToString(), "INVALID_ARGUMENT: 3 is odd");
}

Result<std::unique_ptr<int>> Boxed(int n) { return std::make_unique<int>(n); }

Status Unbox(int& out) {
  std::unique_ptr<int> box;
  SEEKD_ASSIGN_OR_RETURN(box, Boxed(7));  // into an existing lvalue, by move
  out = *box;
  SEEKD_ASSIGN_OR_RETURN(auto pair, Result<std::map<int, int>>(std::map<int, int>{{1, 2}}));
  out += pair.at(1);
  return Status::Ok();
}

TEST(StatusTest, AssignOrReturnMovesIntoAnExistingValue) {
  int out = 0;
  ASSERT_TRUE(Unbox(out).ok());
  EXPECT_EQ(out, 9);
}

TEST(StatusTest, QuotedValuesNeverGrowWithTheInput) {
  EXPECT_EQ(Quoted("mug"), "'mug'");
  const std::string long_value(1000, 'x');
  EXPECT_EQ(Quoted(long_value, 4), "'xxxx...' (1000 bytes)");
  EXPECT_EQ(Status::NotFound("no map").WithPrefix("search").message(), "search: no map");
  EXPECT_TRUE(Status::Ok().WithPrefix("search").ok());
}

}  // namespace
}  // namespace seekd

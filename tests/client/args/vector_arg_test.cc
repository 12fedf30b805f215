#include "client/args/vector_arg.h"

#include <gtest/gtest.h>

#include <ostream>

namespace pumatune::cli {
namespace {

TEST(ParseVector6, ParsesSixNumbersWithWhitespaceAndSigns) {
  const absl::StatusOr<robot::Vector6> v = ParseVector6("--q", " 0, 0.785398 ,-3.5,1e-3,+2,6 ");
  ASSERT_TRUE(v.ok()) << v.status();
  EXPECT_EQ(*v, (robot::Vector6() << 0, 0.785398, -3.5, 1e-3, 2, 6).finished());
}

TEST(ParseVector6, ParsesFullPrecision) {
  const absl::StatusOr<robot::Vector6> v =
      ParseVector6("--q", "0.1,0.2,0.30000000000000004,1e-300,-0,3.141592653589793");
  ASSERT_TRUE(v.ok()) << v.status();
  EXPECT_EQ((*v)[2], 0.30000000000000004);
  EXPECT_EQ((*v)[5], 3.141592653589793);
}

struct BadVector {
  const char* text;
  const char* message;
};

// Prints the case by its text in CTest's listing rather than as raw bytes.
void PrintTo(const BadVector& v, std::ostream* os) { *os << "'" << v.text << "'"; }

class ParseVector6Error : public testing::TestWithParam<BadVector> {};

TEST_P(ParseVector6Error, NamesTheFlagAndTheProblem) {
  const absl::StatusOr<robot::Vector6> v = ParseVector6("--qd", GetParam().text);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(v.status().message(), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    All, ParseVector6Error,
    testing::Values(
        BadVector{"0,0,0,0,0", "--qd: expected 6 comma-separated numbers, got 5"},
        BadVector{"0,0,0,0,0,0,0", "--qd: expected 6 comma-separated numbers, got 7"},
        BadVector{"", "--qd: expected 6 comma-separated numbers, got 0"},
        BadVector{"  ", "--qd: expected 6 comma-separated numbers, got 0"},
        BadVector{"0 0 0 0 0 0", "--qd: expected 6 comma-separated numbers, got 1"},
        BadVector{"0,0,nan,0,0,0", "--qd: element 3 is not a finite number ('nan')"},
        BadVector{"inf,0,0,0,0,0", "--qd: element 1 is not a finite number ('inf')"},
        BadVector{"0,0,0,0,0,1e999", "--qd: element 6 is not a finite number ('1e999')"},
        BadVector{"0,,0,0,0,0", "--qd: element 2 is not a finite number ('')"},
        BadVector{"0,0,0,abc,0,0", "--qd: element 4 is not a finite number ('abc')"},
        BadVector{"0,0,0,0,1.5x,0", "--qd: element 5 is not a finite number ('1.5x')"}));

}  // namespace
}  // namespace pumatune::cli

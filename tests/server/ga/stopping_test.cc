#include "server/ga/stopping.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "gtest/gtest.h"

namespace pumatune::ga {
namespace {

StoppingOptions Window(StallTest test) {
  StoppingOptions o;
  o.stall_generations = 50;
  o.function_tolerance = 1e-6;
  o.stall_test = test;
  return o;
}

// f_g = f0 * 0.99^g: the best still falls by 1 % per generation.
std::vector<double> Falling(double f0, int generations) {
  std::vector<double> f;
  for (int g = 0; g <= generations; ++g) f.push_back(f0 * std::pow(0.99, g));
  return f;
}

TEST(Stalled, MatlabTestStopsASmallFitnessThatStillFalls) {
  EXPECT_TRUE(Stalled(Falling(1e-4, 84), Window(StallTest::kMatlab)));
  EXPECT_FALSE(Stalled(Falling(1e-4, 84), Window(StallTest::kRelative)));
}

TEST(Stalled, BothAgreeAtUnitScale) {
  // |f| ~ 1e4: |delta f| / (|f| + 1) and |delta f| / |f| differ by 1e-4 relative.
  EXPECT_FALSE(Stalled(Falling(1e4, 84), Window(StallTest::kMatlab)));
  EXPECT_FALSE(Stalled(Falling(1e4, 84), Window(StallTest::kRelative)));
}

TEST(Stalled, FlatHistoryStallsAtAnyScaleAndAtZero) {
  for (double f : {0.0, 1e-12, 1.0, -3.0}) {
    const std::vector<double> flat(60, f);
    EXPECT_TRUE(Stalled(flat, Window(StallTest::kMatlab))) << f;
    EXPECT_TRUE(Stalled(flat, Window(StallTest::kRelative))) << f;
  }
}

TEST(Stalled, ADropFromZeroIsNeverAStall) {
  std::vector<double> f(60, 0.0);
  f.back() = -1e-300;
  EXPECT_FALSE(Stalled(f, Window(StallTest::kRelative)));
}

TEST(Stalled, NeedsMoreThanTheWindow) {
  EXPECT_FALSE(Stalled(std::vector<double>(51, 1.0), Window(StallTest::kRelative)));
  EXPECT_TRUE(Stalled(std::vector<double>(52, 1.0), Window(StallTest::kRelative)));
}

TEST(CheckStop, MaxEvaluationsOnceReachedAfterGenerationsAndZeroIsNone) {
  StoppingOptions o;
  o.generations = 100;
  o.max_evaluations = 50;
  State s;
  s.generation = 3;
  s.best_history = {4, 3, 2, 1};
  s.evaluations = 49;
  EXPECT_EQ(CheckStop(o, s, false), std::nullopt);
  s.evaluations = 50;
  EXPECT_EQ(CheckStop(o, s, false), StopReason::kMaxEvaluations);
  s.generation = 100;
  EXPECT_EQ(CheckStop(o, s, false), StopReason::kGenerations);
  s.generation = 3;
  o.max_evaluations = 0;
  s.evaluations = int64_t{1} << 40;
  EXPECT_EQ(CheckStop(o, s, false), std::nullopt);
  EXPECT_EQ(StopReasonName(StopReason::kMaxEvaluations), "max evaluations");
}

}  // namespace
}  // namespace pumatune::ga

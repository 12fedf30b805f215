#include "server/ga/polish/pattern_search.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pumatune::ga::polish {
namespace {

using ::testing::HasSubstr;
using Objective = std::function<double(absl::Span<const double>)>;

std::vector<uint64_t> PointBits(absl::Span<const double> values) {
  std::vector<uint64_t> bits;
  for (double v : values) bits.push_back(std::bit_cast<uint64_t>(v));
  return bits;
}

// Polls and advances until done or `max_iterations` polls, appending every polled point to
// `polled` if given.
PatternSearchState RunSearch(const PatternSearchOptions& options, PatternSearchState state,
                             const Objective& f, int max_iterations = 1 << 30,
                             std::vector<double>* polled = nullptr) {
  const size_t n = state.center.size();
  while (!state.done && state.iteration < max_iterations) {
    const std::vector<double> points = Poll(options, state);
    std::vector<double> values;
    for (size_t i = 0; i < points.size(); i += n) {
      values.push_back(f(absl::MakeConstSpan(points).subspan(i, n)));
    }
    if (polled != nullptr) polled->insert(polled->end(), points.begin(), points.end());
    state = Advance(options, state, points, values);
  }
  return state;
}

PatternSearchState Start(const PatternSearchOptions& options, const std::vector<double>& center,
                         const Objective& f) {
  return StartPatternSearch(options, center, f(center));
}

// f(u) = sum_j (j + 1) d_j^2 + 0.5 sum_j d_j d_{j+1}, d = u - c: convex (diagonally dominant),
// minimum 0 at u = c.
Objective ShiftedQuadratic(std::vector<double> c) {
  return [c = std::move(c)](absl::Span<const double> u) {
    double f = 0.0;
    for (size_t j = 0; j < c.size(); ++j) {
      const double d = u[j] - c[j];
      f += (j + 1.0) * d * d;
      if (j + 1 < c.size()) f += 0.5 * d * (u[j + 1] - c[j + 1]);
    }
    return f;
  };
}

// Rosenbrock on x = 4 u - 2 in [-2, 2]^n, minimum 0 at x = 1 (u = 0.75).
double Rosenbrock(absl::Span<const double> u) {
  double f = 0.0;
  for (size_t j = 0; j + 1 < u.size(); ++j) {
    const double x = 4.0 * u[j] - 2.0;
    const double y = 4.0 * u[j + 1] - 2.0;
    f += 100.0 * (y - x * x) * (y - x * x) + (1.0 - x) * (1.0 - x);
  }
  return f;
}

PatternSearchOptions WithBudget(int64_t max_evaluations) {
  PatternSearchOptions options;
  options.max_evaluations = max_evaluations;
  return options;
}

TEST(PatternSearch, ConvergesOnAShiftedQuadraticIn5D) {
  const std::vector<double> c = {0.3, 0.55, 0.71, 0.42, 0.6};
  const Objective f = ShiftedQuadratic(c);
  // It converges in 63 polls, 630 evaluations.
  const PatternSearchOptions options = WithBudget(2000);
  const PatternSearchState end =
      RunSearch(options, Start(options, {0.5, 0.5, 0.5, 0.5, 0.5}, f), f);
  EXPECT_EQ(end.reason, PatternSearchStop::kMeshTolerance);
  EXPECT_LE(end.evaluations, 700);
  EXPECT_LT(end.f_center, 1e-8);
  EXPECT_EQ(end.f_center, f(end.center));
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(end.center[j], c[j], 1e-5);
}

TEST(PatternSearch, ReducesA10DRosenbrockFromANearbyPoint) {
  std::vector<double> u0(10);
  for (int j = 0; j < 10; ++j) u0[j] = 0.75 + (j % 2 == 0 ? 0.05 : -0.03);  // x = 1.2, 0.88.
  // f = 229.5 at the start; the budget runs out before the mesh tolerance (reached at 2660).
  const PatternSearchOptions options = WithBudget(2000);
  const PatternSearchState start = Start(options, u0, Rosenbrock);
  const PatternSearchState end = RunSearch(options, start, Rosenbrock);
  EXPECT_EQ(end.evaluations, 2000);
  EXPECT_EQ(end.reason, PatternSearchStop::kMaxEvaluations);
  EXPECT_LT(end.f_center, 1e-4 * start.f_center);
}

TEST(PatternSearch, NeverExceedsTheBudgetNorLeavesTheBox) {
  // The minimum lies outside the box, and the start is on its bounds, so points are projected.
  const Objective f = ShiftedQuadratic({-0.5, 1.5, 0.3, 1.2, -0.1});
  const PatternSearchOptions options = WithBudget(37);
  PatternSearchState state = Start(options, {0.0, 1.0, 0.5, 0.5, 0.5}, f);
  EXPECT_EQ(Poll(options, state).size(), 8u * 5);  // -e_1 and +e_2 would not move.
  while (!state.done) {
    const std::vector<double> points = Poll(options, state);
    const size_t k = points.size() / 5;
    ASSERT_GE(k, 1u);
    ASSERT_LE(static_cast<int64_t>(k), options.max_evaluations - state.evaluations);
    std::vector<double> values;
    for (size_t i = 0; i < k; ++i) {
      const auto row = absl::MakeConstSpan(points).subspan(i * 5, 5);
      for (double u : row) ASSERT_TRUE(u >= 0.0 && u <= 1.0) << u;
      EXPECT_NE(std::vector<double>(row.begin(), row.end()), state.center);
      for (size_t h = 0; h < i; ++h) {
        EXPECT_NE(row, absl::MakeConstSpan(points).subspan(h * 5, 5));
      }
      values.push_back(f(row));
    }
    state = Advance(options, state, points, values);
  }
  EXPECT_EQ(state.evaluations, 37);
  EXPECT_EQ(state.reason, PatternSearchStop::kMaxEvaluations);
  EXPECT_TRUE(Poll(options, state).empty());
  EXPECT_EQ(state.center[0], 0.0);
  EXPECT_EQ(state.center[1], 1.0);
  EXPECT_EQ(state.center[3], 1.0);
}

TEST(PatternSearch, AShortBudgetPollsTheFirstDirections) {
  const Objective f = ShiftedQuadratic({0.2, 0.3, 0.4, 0.5, 0.6});
  const PatternSearchOptions options = WithBudget(3);
  const PatternSearchState start = Start(options, {0.5, 0.5, 0.5, 0.5, 0.5}, f);
  const std::vector<double> points = Poll(options, start);
  // +e_1, +e_2, +e_3 at D = 0.1.
  EXPECT_EQ(points, (std::vector<double>{0.6, 0.5, 0.5, 0.5, 0.5,  //
                                         0.5, 0.6, 0.5, 0.5, 0.5,  //
                                         0.5, 0.5, 0.6, 0.5, 0.5}));
  const PatternSearchState end = RunSearch(options, start, f);
  EXPECT_EQ(end.iteration, 1);
  EXPECT_EQ(end.evaluations, 3);
  EXPECT_TRUE(end.done);
  EXPECT_EQ(end.reason, PatternSearchStop::kMaxEvaluations);
}

TEST(PatternSearch, BestPollPointWinsTiesByIndexAndExpandsTheMesh) {
  PatternSearchOptions options = WithBudget(100);
  options.initial_mesh = 0.25;
  const PatternSearchState start = StartPatternSearch(options, std::vector<double>{0.5, 0.5}, 1.0);
  const std::vector<double> points = Poll(options, start);
  ASSERT_EQ(points.size(), 8u);
  const PatternSearchState next = Advance(options, start, points, {2.0, 0.5, 0.5, 3.0});
  EXPECT_EQ(next.accepted, 1);
  EXPECT_EQ(next.center, (std::vector<double>{0.5, 0.75}));
  EXPECT_EQ(next.f_center, 0.5);
  EXPECT_EQ(next.mesh, 0.5);
  // From (0.5, 0.75) with D = 0.5: (1, 0.75), (0.5, 1) clipped, (0, 0.75), (0.5, 0.25).
  const PatternSearchState capped =
      Advance(options, next, Poll(options, next), {0.0, 1.0, 1.0, 1.0});
  EXPECT_EQ(capped.center, (std::vector<double>{1.0, 0.75}));
  EXPECT_EQ(capped.mesh, 1.0);  // min(2 * 0.5, 1).
  // From (1, 0.75) with D = 1, +e_1 does not move: (1, 1), (0, 0.75), (1, 0).
  const std::vector<double> three = Poll(options, capped);
  EXPECT_EQ(three, (std::vector<double>{1.0, 1.0, 0.0, 0.75, 1.0, 0.0}));
  const PatternSearchState tie = Advance(options, capped, three, {0.0, 0.0, 0.0});
  EXPECT_EQ(tie.accepted, -1);  // No strict decrease.
  EXPECT_EQ(tie.mesh, 0.5);
}

TEST(PatternSearch, AnOptimalCenterShrinksTheMeshInPlace) {
  const std::vector<double> c = {0.5, 0.25, 0.75};
  const Objective f = ShiftedQuadratic(c);
  const PatternSearchOptions options = WithBudget(1000);
  const PatternSearchState end = RunSearch(options, Start(options, c, f), f);
  // 0.1 * 0.5^17 = 7.6e-7 is the first mesh below 1e-6.
  EXPECT_EQ(end.reason, PatternSearchStop::kMeshTolerance);
  EXPECT_EQ(end.iteration, 17);
  EXPECT_EQ(end.evaluations, 17 * 6);
  EXPECT_EQ(end.mesh, 0.1 * std::pow(0.5, 17));
  EXPECT_EQ(PointBits(end.center), PointBits(c));
  EXPECT_EQ(end.f_center, 0.0);
  EXPECT_EQ(end.accepted, -1);
}

TEST(PatternSearch, PackUnpackIsBitExact) {
  const Objective f = ShiftedQuadratic({0.3, 0.55, 0.71});
  const PatternSearchOptions options = WithBudget(500);
  const PatternSearchState start = Start(options, {0.1, 0.9, 0.5}, f);
  for (const PatternSearchState& s :
       {start, RunSearch(options, start, f, 3), RunSearch(options, start, f)}) {
    const std::vector<double> packed = Pack(s);
    ASSERT_EQ(packed.size(), 2u * 3 + 6);
    const absl::StatusOr<PatternSearchState> back = Unpack(packed, 3);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(PointBits(Pack(*back)), PointBits(packed));
    EXPECT_EQ(PointBits(back->center), PointBits(s.center));
    EXPECT_EQ(back->iteration, s.iteration);
    EXPECT_EQ(back->evaluations, s.evaluations);
    EXPECT_EQ(back->accepted, s.accepted);
    EXPECT_EQ(back->done, s.done);
    EXPECT_EQ(back->reason, s.reason);
  }
}

// Stored after 7 polls and resumed; with the search step, after the first poll that leaves an
// s_k pending.
TEST(PatternSearch, AResumedRunIsBitIdentical) {
  const Objective f = ShiftedQuadratic({0.3, 0.55, 0.71, 0.42});
  for (bool combined : {false, true}) {
    PatternSearchOptions options = WithBudget(300);
    options.combined_search = combined;
    const PatternSearchState start = Start(options, {0.9, 0.1, 0.5, 0.5}, f);
    std::vector<double> whole, split;
    const PatternSearchState end = RunSearch(options, start, f, 1 << 30, &whole);
    int polls = 7;
    if (combined) {
      polls = 1;
      while (polls < 50 && RunSearch(options, start, f, polls).search.empty()) ++polls;
    }
    const PatternSearchState first = RunSearch(options, start, f, polls, &split);
    ASSERT_FALSE(first.done);
    EXPECT_EQ(first.search.empty(), !combined);
    const std::vector<double> stored = Pack(first);
    const absl::StatusOr<PatternSearchState> resumed = Unpack(stored, 4);
    ASSERT_TRUE(resumed.ok()) << resumed.status();
    const PatternSearchState end_resumed = RunSearch(options, *resumed, f, 1 << 30, &split);
    EXPECT_EQ(PointBits(split), PointBits(whole));
    EXPECT_EQ(PointBits(Pack(end_resumed)), PointBits(Pack(end)));
  }
}

// Poll 1 from (0.5, 0.5) with D = 0.25 finds decreases on +e_1 and +e_2 and takes +e_2; s_2
// applies +e_1's move to the new center. s_2 wins poll 2, whose +e_1 point improves again, but
// s_3 = (1, 0.75) would be poll 3's +e_1 point and is left out.
TEST(PatternSearch, TheSearchStepTakesEveryImprovingAxisAtOnce) {
  PatternSearchOptions options = WithBudget(100);
  options.initial_mesh = 0.25;
  options.combined_search = true;
  const PatternSearchState start = StartPatternSearch(options, std::vector<double>{0.5, 0.5}, 1.0);
  const std::vector<double> poll1 = Poll(options, start);
  ASSERT_EQ(poll1, (std::vector<double>{0.75, 0.5, 0.5, 0.75, 0.25, 0.5, 0.5, 0.25}));
  const PatternSearchState second = Advance(options, start, poll1, {0.5, 0.4, 2.0, 3.0});
  EXPECT_EQ(second.accepted, 1);
  EXPECT_EQ(second.center, (std::vector<double>{0.5, 0.75}));
  EXPECT_EQ(second.search, (std::vector<double>{0.75, 0.75}));
  // s_2 first, then the axis points around (0.5, 0.75) with D = 0.5.
  const std::vector<double> poll2 = Poll(options, second);
  ASSERT_EQ(poll2, (std::vector<double>{0.75, 0.75, 1.0, 0.75, 0.5, 1.0, 0.0, 0.75, 0.5, 0.25}));
  const PatternSearchState third = Advance(options, second, poll2, {0.1, 0.3, 0.9, 0.9, 0.9});
  EXPECT_EQ(third.accepted, 0);
  EXPECT_EQ(third.center, (std::vector<double>{0.75, 0.75}));
  EXPECT_EQ(third.mesh, 1.0);
  EXPECT_TRUE(third.search.empty());
  EXPECT_EQ(Poll(options, third).size(), 4u * 2);
  // Without the step, the same first poll leaves no search point.
  options.combined_search = false;
  EXPECT_TRUE(Advance(options, start, poll1, {0.5, 0.4, 2.0, 3.0}).search.empty());
}

// On a 10-D quadratic started far from its minimum, the poll alone moves one coordinate per 20
// evaluations; the search step moves all that improve.
TEST(PatternSearch, TheSearchStepDescendsFasterOnTheSameBudget) {
  const std::vector<double> c = {0.8, 0.2, 0.7, 0.3, 0.65, 0.35, 0.9, 0.1, 0.6, 0.4};
  const Objective f = ShiftedQuadratic(c);
  const std::vector<double> u0(10, 0.5);
  for (int64_t budget : {105, 210, 420}) {
    PatternSearchOptions poll_only = WithBudget(budget);
    PatternSearchOptions combined = poll_only;
    combined.combined_search = true;
    const double f_poll = RunSearch(poll_only, Start(poll_only, u0, f), f).f_center;
    const double f_combined = RunSearch(combined, Start(combined, u0, f), f).f_center;
    EXPECT_LT(f_combined, 0.5 * f_poll) << budget << " evaluations";
  }
}

TEST(PatternSearch, UnpackRejectsBadStates) {
  const std::vector<double> good = {0.5, 0.5, 1.0, 0.1, 2.0, 8.0, 3.0, 0.0};
  ASSERT_TRUE(Unpack(good, 2).ok());
  auto message = [&](int field, double value, int n = 2) {
    std::vector<double> bad = good;
    if (field >= 0) bad[field] = value;
    const absl::Status s = Unpack(bad, n).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
    return std::string(s.message());
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message(-1, 0.0, 3), HasSubstr("must hold 2n + 6 = 12 values (or n + 6 = 9), got 8"));
  EXPECT_THAT(message(-1, 0.0, 0), HasSubstr("n must be >= 1"));
  EXPECT_THAT(message(1, 1.5), HasSubstr("center must lie in [0, 1], got 1.5"));
  EXPECT_THAT(message(0, nan), HasSubstr("center must lie in [0, 1], got nan"));
  EXPECT_THAT(message(2, nan), HasSubstr("f_center must be finite"));
  EXPECT_THAT(message(3, 0.0), HasSubstr("mesh must be in (0, 1] while running"));
  EXPECT_THAT(message(3, 2.0), HasSubstr("mesh must be in (0, 1]"));
  EXPECT_THAT(message(4, 0.5), HasSubstr("iteration must be an integer"));
  EXPECT_THAT(message(5, -1.0), HasSubstr("evaluations must be an integer"));
  EXPECT_THAT(message(6, 5.0), HasSubstr("accepted must be an integer in [-1, 2n], got 5"));
  EXPECT_THAT(message(7, 3.0), HasSubstr("reason must be 0, 1 or 2, got 3"));
}

// The layout with s_k (2n + 6 values), and the one before it (n + 6), read as no s_k.
TEST(PatternSearch, UnpackReadsTheSearchPoint) {
  const std::vector<double> legacy = {0.5, 0.5, 1.0, 0.1, 2.0, 8.0, 3.0, 0.0};
  const absl::StatusOr<PatternSearchState> old = Unpack(legacy, 2);
  ASSERT_TRUE(old.ok()) << old.status();
  EXPECT_TRUE(old->search.empty());
  EXPECT_EQ(Pack(*old), (std::vector<double>{0.5, 0.5, 1.0, 0.1, 2.0, 8.0, 3.0, 0.0, 0.5, 0.5}));
  std::vector<double> with = Pack(*old);
  with[8] = 0.6;
  const absl::StatusOr<PatternSearchState> back = Unpack(with, 2);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->search, (std::vector<double>{0.6, 0.5}));
  with[9] = -0.1;
  EXPECT_THAT(Unpack(with, 2).status().message(), HasSubstr("s_k must lie in [0, 1], got -0.1"));
}

TEST(PatternSearch, ValidateNamesTheField) {
  auto message = [](const std::function<void(PatternSearchOptions&)>& change) {
    PatternSearchOptions o = WithBudget(100);
    change(o);
    const absl::Status s = Validate(o);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
    return std::string(s.message());
  };
  EXPECT_TRUE(Validate(WithBudget(100)).ok());
  EXPECT_EQ(message([](auto& o) { o.expansion = 0.5; }), "polish.expansion must be >= 1, got 0.5");
  EXPECT_EQ(message([](auto& o) { o.contraction = 1.0; }),
            "polish.contraction must be in (0, 1), got 1");
  EXPECT_EQ(message([](auto& o) { o.initial_mesh = 1.5; }),
            "polish.initial_mesh must be 0 (for 0.1) or in (0, 1], got 1.5");
  EXPECT_EQ(message([](auto& o) { o.mesh_tolerance = 0.2; }),
            "polish.mesh_tolerance must be in [2^-52, initial mesh 0.1], got 0.2");
  EXPECT_THAT(message([](auto& o) { o.mesh_tolerance = 1e-20; }),
              HasSubstr("polish.mesh_tolerance must be in [2^-52"));
  EXPECT_EQ(message([](auto& o) { o.max_evaluations = 0; }),
            "polish.max_evaluations must be in [1, 2^53], got 0");
  EXPECT_THAT(message([](auto& o) { o.expansion = std::numeric_limits<double>::infinity(); }),
              HasSubstr("polish.expansion"));
  EXPECT_THAT(message([](auto& o) { o.contraction = std::nan(""); }),
              HasSubstr("polish.contraction"));
}

}  // namespace
}  // namespace pumatune::ga::polish

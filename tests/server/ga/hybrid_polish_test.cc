// The hybrid polish after the islands (server/ga/hybrid_polish.h), run by the engine.
#include "server/ga/hybrid_polish.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/ga/engine.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/server/ga/test_support.h"

namespace pumatune::ga {
namespace {

using testing::BoxProblem;
using testing::SameState;
using testing::ScrambledEvaluator;
using testing::WithDiagnostics;

// A scaled quadratic the GA only roughs out: f = sum (1 + j) (x_j - 0.3 j)^2.
double Valley(absl::Span<const double> x) {
  double f = 0.0;
  for (size_t j = 0; j < x.size(); ++j) f += (1.0 + j) * std::pow(x[j] - 0.3 * j, 2);
  return f;
}

Options Polished() {
  Options o;
  o.seed = 17;
  o.islands = 2;
  o.population_size = 16;
  o.elite_count = 2;
  o.migration.interval = 3;
  o.stopping.generations = 10;
  o.polish.budget_fraction = 0.5;
  return o;
}

std::vector<State> PolishHistory(const Options& o, BatchEvaluator* evaluator, Outcome* outcome) {
  absl::StatusOr<Engine> engine = Engine::Create(BoxProblem(4, -2, 2), o, evaluator);
  EXPECT_TRUE(engine.ok()) << engine.status();
  std::vector<State> history;
  engine->set_observer([&](const GenerationEvent&, const State& s) { history.push_back(s); });
  absl::StatusOr<Outcome> out = engine->Run();
  EXPECT_TRUE(out.ok()) << out.status();
  if (outcome != nullptr && out.ok()) *outcome = *out;
  return history;
}

ThreadPoolEvaluator Pool(int threads) {
  return *ThreadPoolEvaluator::Create(
      threads, [](absl::Span<const double> g) { return WithDiagnostics(Valley(g)); });
}

TEST(HybridPolish, FollowsTheIslandsWithinItsBudgetAndImprovesTheBest) {
  ThreadPoolEvaluator pool = Pool(2);
  Outcome polished, plain;
  const std::vector<State> h = PolishHistory(Polished(), &pool, &polished);
  Options o = Polished();
  o.polish.budget_fraction = 0;
  const std::vector<State> islands_only = PolishHistory(o, &pool, &plain);
  ASSERT_EQ(islands_only.size(), 11u);
  ASSERT_GT(h.size(), 12u);
  // The first 11 generations are the islands', bit for bit.
  for (size_t g = 0; g < 11; ++g) EXPECT_TRUE(SameState(h[g], islands_only[g])) << g;
  const int64_t island_evaluations = h[10].evaluations;
  const int64_t budget = std::llround(0.5 * island_evaluations);
  for (size_t g = 11; g < h.size(); ++g) {
    ASSERT_TRUE(h[g].polish.has_value()) << g;
    EXPECT_EQ(h[g].polish->budget, budget);
    EXPECT_TRUE(h[g].migrations.empty());
    EXPECT_LE(h[g].best_history.back(), h[g - 1].best_history.back());
  }
  EXPECT_LE(h.back().evaluations - island_evaluations, budget);
  EXPECT_TRUE(h.back().polish->search.done);
  EXPECT_EQ(polished.reason, StopReason::kGenerations);
  EXPECT_EQ(polished.generation, static_cast<int>(h.size()) - 1);
  // 103 evaluations take the islands' 0.041 to 0.0031 here.
  EXPECT_LT(polished.fitness, 0.1 * plain.fitness);
}

// Both with and without the combined search step, whose pending point the stored states carry.
TEST(HybridPolish, IsDeterministicAndResumesMidPolishBitForBit) {
  ThreadPoolEvaluator one = Pool(1);
  ScrambledEvaluator scrambled(Valley);
  for (bool combined : {false, true}) {
    Options o = Polished();
    o.polish.combined_search = combined;
    const std::vector<State> a = PolishHistory(o, &one, nullptr);
    const std::vector<State> b = PolishHistory(o, &scrambled, nullptr);
    ASSERT_EQ(a.size(), b.size());
    for (size_t g = 0; g < a.size(); ++g) EXPECT_TRUE(SameState(a[g], b[g])) << g;
    EXPECT_EQ(a[13].polish->search.search.empty(), !combined);
    for (size_t stored : {size_t{10}, size_t{11}, size_t{13}, size_t{14}, a.size() - 2}) {
      absl::StatusOr<Engine> resumed = Engine::Resume(BoxProblem(4, -2, 2), o, &one, a[stored]);
      ASSERT_TRUE(resumed.ok()) << resumed.status();
      absl::StatusOr<Outcome> out = resumed->Run();
      ASSERT_TRUE(out.ok());
      EXPECT_TRUE(SameState(resumed->state(), a.back())) << stored;
      EXPECT_EQ(resumed->state().evaluations, a.back().evaluations) << stored;
    }
  }
}

// The option reaches the polish: on the same 103 polled points the search step takes the
// islands' 0.041 to 3.2e-4 where the poll alone reaches 3.1e-3.
TEST(HybridPolish, TheCombinedSearchStepGoesFurtherOnTheSameBudget) {
  ThreadPoolEvaluator pool = Pool(1);
  Outcome poll_only, combined;
  const std::vector<State> a = PolishHistory(Polished(), &pool, &poll_only);
  Options o = Polished();
  o.polish.combined_search = true;
  const std::vector<State> b = PolishHistory(o, &pool, &combined);
  EXPECT_EQ(a.back().polish->search.evaluations, a.back().polish->budget);
  EXPECT_EQ(b.back().polish->search.evaluations, b.back().polish->budget);
  EXPECT_LT(combined.fitness, 0.2 * poll_only.fitness);
}

TEST(HybridPolish, NotAfterAFitnessLimitAndCancellable) {
  ThreadPoolEvaluator pool = Pool(1);
  Options o = Polished();
  o.stopping.fitness_limit = 1e9;
  Outcome out;
  EXPECT_EQ(PolishHistory(o, &pool, &out).size(), 1u);
  EXPECT_EQ(out.reason, StopReason::kFitnessLimit);

  absl::StatusOr<Engine> engine = Engine::Create(BoxProblem(4, -2, 2), Polished(), &pool);
  bool cancel = false;
  engine->set_cancel([&] { return cancel; });
  engine->set_observer([&](const GenerationEvent& e, const State&) {
    if (e.generation == 12) cancel = true;
  });
  absl::StatusOr<Outcome> cancelled = engine->Run();
  ASSERT_TRUE(cancelled.ok());
  EXPECT_EQ(cancelled->reason, StopReason::kCancelled);
  EXPECT_EQ(cancelled->generation, 12);
}

TEST(HybridPolish, StateRoundTripsAndBadStatesAreDataLoss) {
  ThreadPoolEvaluator pool = Pool(1);
  const std::vector<State> h = PolishHistory(Polished(), &pool, nullptr);
  const PolishState& p = *h[12].polish;
  const std::vector<double> packed = PackPolish(p);
  absl::StatusOr<PolishState> back = UnpackPolish(packed, 4);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_TRUE(testing::SameBits(PackPolish(*back), packed));
  EXPECT_EQ(UnpackPolish(packed, 5).status().code(), absl::StatusCode::kDataLoss);
  // The layout before the tag: reason, island, budget, the center, the six scalars.
  std::vector<double> before(packed.begin(), packed.begin() + 3);
  before.insert(before.end(), packed.begin() + 5, packed.begin() + 5 + 4 + 6);
  absl::StatusOr<PolishState> old = UnpackPolish(before, 4);
  ASSERT_TRUE(old.ok()) << old.status();
  EXPECT_EQ(old->search.center, p.search.center);
  EXPECT_EQ(old->search.mesh, p.search.mesh);
  EXPECT_EQ(old->budget, p.budget);
  std::vector<double> bad = packed;
  bad[0] = 2.5;  // Not a stop reason.
  EXPECT_EQ(UnpackPolish(bad, 4).status().code(), absl::StatusCode::kDataLoss);
  bad = packed;
  bad[2] = 0;  // No budget.
  EXPECT_EQ(UnpackPolish(bad, 4).status().code(), absl::StatusCode::kDataLoss);
  // A tagged state whose gene count is not a whole number in [1, 1e6] is not read as the n it
  // would truncate to.
  for (const double n : {4.5, 0.0, -4.0, 2e6, std::nan("")}) {
    bad = packed;
    bad[4] = n;
    EXPECT_EQ(UnpackPolish(bad, 4).status().code(), absl::StatusCode::kDataLoss) << n;
  }
}

TEST(HybridPolish, ValidateNamesTheField) {
  PolishOptions o;
  o.budget_fraction = 1.5;
  EXPECT_THAT(ValidatePolish(o).message(), ::testing::HasSubstr("polish.budget_fraction"));
  o.budget_fraction = 0.1;
  o.initial_mesh = 2;
  EXPECT_THAT(ValidatePolish(o).message(), ::testing::HasSubstr("polish.initial_mesh"));
  EXPECT_TRUE(ValidatePolish(PolishOptions{}).ok());
}

}  // namespace
}  // namespace pumatune::ga

// Islands of different algorithms in one engine: CMA-ES islands alone and beside GA islands,
// with migration between them (server/ga/cmaes/cmaes_island.h).
#include <algorithm>
#include <cmath>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/ga/cmaes/cmaes_island.h"
#include "server/ga/engine.h"
#include "server/ga/population/ids.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/server/ga/test_support.h"

namespace pumatune::ga {
namespace {

using testing::BoxProblem;
using testing::Rastrigin;
using testing::SameState;
using testing::ScrambledEvaluator;
using testing::Sphere;
using testing::WithDiagnostics;

// Sphere shifted off the box's centre: f = sum (x_j - 1.1 - 0.1 j)^2.
double ShiftedSphere(absl::Span<const double> x) {
  double f = 0.0;
  for (size_t j = 0; j < x.size(); ++j) f += std::pow(x[j] - 1.1 - 0.1 * j, 2);
  return f;
}

ThreadPoolEvaluator Pool(int threads, double (*f)(absl::Span<const double>)) {
  return *ThreadPoolEvaluator::Create(
      threads, [f](absl::Span<const double> g) { return WithDiagnostics(f(g)); });
}

// GA, CMA-ES, GA islands on a 6-D Rastrigin, migrating every 3 generations.
Options Mixed() {
  Options o;
  o.seed = 99;
  o.islands = 3;
  o.population_size = 20;
  o.elite_count = 2;
  o.algorithms = {Algorithm::kGa, Algorithm::kCmaes, Algorithm::kGa};
  o.migration.interval = 3;
  o.migration.direction = MigrationDirection::kBoth;
  o.stopping.generations = 30;
  return o;
}

std::vector<State> History(const Problem& problem, const Options& o, BatchEvaluator* evaluator) {
  absl::StatusOr<Engine> engine = Engine::Create(problem, o, evaluator);
  EXPECT_TRUE(engine.ok()) << engine.status();
  std::vector<State> history;
  engine->set_observer([&](const GenerationEvent&, const State& s) { history.push_back(s); });
  EXPECT_TRUE(engine->Run().ok());
  return history;
}

TEST(Archipelago, CmaesIslandSolvesAShiftedSphereAndNeverLosesItsBest) {
  Options o;
  o.seed = 5;
  o.islands = 1;
  o.population_size = 20;
  o.algorithms = {Algorithm::kCmaes};
  o.stopping.generations = 150;
  o.stopping.stall_generations = 1000;
  ThreadPoolEvaluator pool = Pool(2, ShiftedSphere);
  const std::vector<State> h = History(BoxProblem(8, -5, 5), o, &pool);
  ASSERT_EQ(h.size(), 151u);
  // lambda = 4 + floor(3 ln 8) = 10 samples and the best so far.
  EXPECT_EQ(h[1].islands[0].size(), 11);
  EXPECT_EQ(CmaesOf(h[1].islands[0])->lambda, 10);
  for (size_t g = 1; g < h.size(); ++g) {
    const std::vector<double>& scores = h[g].islands[0].scores;
    const double best = *std::min_element(scores.begin(), scores.end());
    const double best_before =
        *std::min_element(h[g - 1].islands[0].scores.begin(), h[g - 1].islands[0].scores.end());
    EXPECT_LE(best, best_before) << g;
    EXPECT_EQ(scores.back(), best) << g;  // Slot lambda holds the best so far.
  }
  EXPECT_LT(h.back().best_history.back(), 1e-10);
  // A GA island of the same budget is far behind: CMA-ES learns the scale.
  o.algorithms = {Algorithm::kGa};
  o.stopping.generations = static_cast<int>((h.back().evaluations - 20) / (20 - o.elite_count));
  const std::vector<State> ga = History(BoxProblem(8, -5, 5), o, &pool);
  EXPECT_GT(ga.back().best_history.back(), 1e3 * h.back().best_history.back());
}

TEST(Archipelago, MigrantsCrossBetweenGaAndCmaesIslands) {
  ThreadPoolEvaluator pool = Pool(2, Rastrigin);
  const std::vector<State> h = History(BoxProblem(6, -5.12, 5.12), Mixed(), &pool);
  ASSERT_EQ(h.size(), 31u);
  const int lambda = CmaesOf(h[1].islands[1])->lambda;
  EXPECT_EQ(lambda, 4 + static_cast<int>(std::floor(3 * std::log(6.0))));
  int into_cmaes = 0, out_of_cmaes = 0;
  for (const Migration& m : h[3].migrations) {
    EXPECT_EQ(m.generation, 3);
    into_cmaes += m.to_island == 1;
    out_of_cmaes += m.from_island == 1;
  }
  // round(0.2 * min(20, lambda + 1)) from each neighbour.
  const int m = static_cast<int>(std::round(0.2 * std::min(20, lambda + 1)));
  EXPECT_EQ(into_cmaes, 2 * m);
  EXPECT_EQ(out_of_cmaes, 2 * m);
  for (const Migration& mig : h[3].migrations) {
    if (mig.to_island != 1) continue;
    const IslandState& cmaes = h[3].islands[1];
    EXPECT_NE(std::find(cmaes.ids.begin(), cmaes.ids.end(), mig.individual_id), cmaes.ids.end());
    EXPECT_NE(ParseId(mig.individual_id).island, 1);
  }
  for (const Migration& mig : h[3].migrations) {
    if (mig.from_island != 1) continue;
    const IslandState& ga = h[3].islands[mig.to_island];
    EXPECT_NE(std::find(ga.ids.begin(), ga.ids.end(), mig.individual_id), ga.ids.end());
  }
  EXPECT_EQ(h.back().best_history.back(),
            *std::min_element(h.back().best_history.begin(), h.back().best_history.end()));
}

TEST(Archipelago, DeterministicForAnyEvaluatorAndResumable) {
  const Problem problem = BoxProblem(6, -5.12, 5.12);
  ThreadPoolEvaluator one = Pool(1, Rastrigin);
  ThreadPoolEvaluator three = Pool(3, Rastrigin);
  ScrambledEvaluator scrambled(Rastrigin);
  const std::vector<State> a = History(problem, Mixed(), &one);
  const std::vector<State> b = History(problem, Mixed(), &three);
  const std::vector<State> c = History(problem, Mixed(), &scrambled);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (size_t g = 0; g < a.size(); ++g) {
    EXPECT_TRUE(SameState(a[g], b[g])) << g;
    EXPECT_TRUE(SameState(a[g], c[g])) << g;
  }
  for (int stored : {0, 1, 3, 7, 29}) {
    absl::StatusOr<Engine> resumed = Engine::Resume(problem, Mixed(), &three, a[stored]);
    ASSERT_TRUE(resumed.ok()) << resumed.status();
    ASSERT_TRUE(resumed->Run().ok());
    EXPECT_TRUE(SameState(resumed->state(), a.back())) << stored;
  }
}

// One CMA-ES island on 4 genes: lambda 4 + floor(3 ln 4) = 8.
Options OneCmaesIsland() {
  Options o;
  o.seed = 3;
  o.islands = 1;
  o.population_size = 10;
  o.elite_count = 2;
  o.algorithms = {Algorithm::kCmaes};
  return o;
}

// A flat fitness stalls CMA-ES at once (TolFun), so every IPOP restart doubles lambda.
ThreadPoolEvaluator Flat() {
  return *ThreadPoolEvaluator::Create(
      1, [](absl::Span<const double>) { return WithDiagnostics(1.0); });
}

TEST(Archipelago, IpopRestartsGrowLambda) {
  // Until max_restarts growths are spent.
  Options o = OneCmaesIsland();
  o.cmaes.max_restarts = 2;
  o.stopping.generations = 200;
  o.stopping.stall_generations = 1000;
  ThreadPoolEvaluator flat = Flat();
  const std::vector<State> h = History(BoxProblem(4, -1, 1), o, &flat);
  const int lambda0 = CmaesOf(h[1].islands[0])->lambda;
  EXPECT_EQ(CmaesOf(h.back().islands[0])->restarts, 2);
  EXPECT_EQ(CmaesOf(h.back().islands[0])->lambda, 4 * lambda0);
  EXPECT_EQ(h.back().islands[0].size(), 4 * lambda0 + 1);
}

TEST(Archipelago, MaxEvaluationsBudgetsACmaesIslandWhoseRestartsGrowLambda) {
  // Restarts double lambda, so generations alone do not fix the cost; max_evaluations does, to
  // within one generation.
  Options o = OneCmaesIsland();
  o.stopping.generations = 10000;
  o.stopping.stall_generations = 10000;
  o.stopping.max_evaluations = 300;
  o.polish.budget_fraction = 0.25;
  ThreadPoolEvaluator flat = Flat();
  absl::StatusOr<Engine> engine = Engine::Create(BoxProblem(4, -1, 1), o, &flat);
  ASSERT_TRUE(engine.ok()) << engine.status();
  std::vector<State> h;
  engine->set_observer([&](const GenerationEvent&, const State& s) { h.push_back(s); });
  absl::StatusOr<Outcome> out = engine->Run();
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->reason, StopReason::kMaxEvaluations);
  const auto last_island =
      std::find_if(h.begin(), h.end(), [](const State& s) { return s.polish.has_value(); }) - 1;
  ASSERT_GT(last_island, h.begin());
  EXPECT_GT(CmaesOf(last_island->islands[0])->restarts, 0);
  EXPECT_GE(last_island->evaluations, 300);
  EXPECT_LT((last_island - 1)->evaluations, 300);
  EXPECT_LT(last_island->evaluations, 300 + CmaesOf(last_island->islands[0])->lambda);
  // The polish follows, within a quarter of the islands' evaluations.
  EXPECT_EQ((last_island + 1)->polish->budget, std::llround(0.25 * last_island->evaluations));
  EXPECT_LE(h.back().evaluations - last_island->evaluations, (last_island + 1)->polish->budget);
}

TEST(Archipelago, RejectsAlgorithmsThatDoNotMatchTheIslands) {
  ThreadPoolEvaluator pool = Pool(1, Sphere);
  Options o = Mixed();
  o.algorithms.pop_back();
  EXPECT_THAT(Engine::Create(BoxProblem(6, -1, 1), o, &pool).status().message(),
              ::testing::HasSubstr("algorithms must be empty"));
  o = Mixed();
  o.cmaes.lambda = 1;
  EXPECT_THAT(Engine::Create(BoxProblem(6, -1, 1), o, &pool).status().message(),
              ::testing::HasSubstr("cmaes.lambda"));
}

}  // namespace
}  // namespace pumatune::ga

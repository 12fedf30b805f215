// NSGA-II islands in the engine (server/ga/nsga2/nsga2_island.h): ZDT1's front within 10,000
// evaluations, constraints, migration between NSGA-II islands, determinism and resume.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "gtest/gtest.h"
#include "server/ga/engine.h"
#include "server/ga/nsga2/front.h"
#include "server/ga/nsga2/nsga2_island.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/server/ga/test_support.h"

namespace pumatune::ga {
namespace {

using testing::BoxProblem;
using testing::SameState;

// ZDT1 (Zitzler, Deb, Thiele 2000): f1 = x1, g = 1 + 9 sum_{i >= 2} x_i / (n - 1),
// f2 = g (1 - sqrt(f1 / g)). Diagnostics {f1, f2}; the scalar fitness is f1 + f2.
Evaluation Zdt1Evaluation(absl::Span<const double> x) {
  double sum = 0.0;
  for (size_t i = 1; i < x.size(); ++i) sum += x[i];
  const double g = 1.0 + 9.0 * sum / (x.size() - 1);
  const double f1 = x[0];
  const double f2 = g * (1.0 - std::sqrt(f1 / g));
  return {f1 + f2, {f1, f2}};
}

// The first `count` diagnostics are the objectives, diagnostic `count` (if any) the violation.
MultiObjective FromDiagnostics(int count) {
  MultiObjective mo;
  mo.count = count;
  mo.objectives = [count](absl::Span<const double> d, absl::Span<double> f, double& violation) {
    for (int j = 0; j < count; ++j) f[j] = d[j];
    violation = d.size() > static_cast<size_t>(count) ? d[count] : 0.0;
  };
  return mo;
}

Options Nsga2(int islands, int population, int generations, uint64_t seed) {
  Options o;
  o.seed = seed;
  o.islands = islands;
  o.population_size = population;
  o.elite_count = 0;
  o.algorithms.assign(islands, Algorithm::kNsga2);
  o.multi_objective = FromDiagnostics(2);
  o.stopping.generations = generations;
  o.stopping.stall_generations = 100000;
  return o;
}

std::vector<double> FinalObjectives(const State& s, const Options& o) {
  std::vector<double> all;
  for (const IslandState& island : s.islands) {
    const IslandObjectives f = ComputeObjectives(o.multi_objective, island);
    all.insert(all.end(), f.f.begin(), f.f.end());
  }
  return all;
}

// The target: hypervolume >= 0.65 of the (1, 1) box (the true front's is 2/3; 50 points
// on it at most 0.656) within 10,000 evaluations, on every seed. Population 50 and eta_m 5
// (eta_m 20 and population 100 reach 0.640).
TEST(Nsga2Engine, Zdt1ReachesTheFrontWithin10000Evaluations) {
  constexpr int kPopulation = 50;
  const Problem problem = BoxProblem(30, 0.0, 1.0);
  ThreadPoolEvaluator pool = *ThreadPoolEvaluator::Create(2, Zdt1Evaluation);
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    Options o = Nsga2(1, kPopulation, 100000, seed);
    o.multi_objective.nsga2.eta_m = 5;
    absl::StatusOr<Engine> engine = Engine::Create(problem, o, &pool);
    ASSERT_TRUE(engine.ok()) << engine.status();
    do {
      ASSERT_TRUE(engine->Step().ok());
    } while (engine->state().evaluations + kPopulation <= 10000);
    const double hv = Hypervolume2D(FinalObjectives(engine->state(), o), {1.0, 1.0});
    RecordProperty(absl::StrFormat("zdt1_hypervolume_seed_%d", seed), absl::StrFormat("%.6f", hv));
    std::printf("ZDT1 seed %d: hypervolume %.6f after %d generations, %d evaluations\n",
                static_cast<int>(seed), hv, engine->state().generation,
                static_cast<int>(engine->state().evaluations));
    EXPECT_GE(hv, 0.65) << "seed " << seed;
    EXPECT_LE(hv, 2.0 / 3.0);
  }
}

// min (x, 1 - x + y^2) subject to x >= 0.5: the constrained front is x in [0.5, 1], y = 0.
Evaluation Constrained(absl::Span<const double> x) {
  const double f1 = x[0], f2 = 1.0 - x[0] + x[1] * x[1];
  return {f1 + f2, {f1, f2, std::max(0.0, 0.5 - x[0])}};
}

TEST(Nsga2Engine, ConstrainedDominationKeepsTheFeasibleFront) {
  const Problem problem = BoxProblem(2, 0.0, 1.0);
  ThreadPoolEvaluator pool = *ThreadPoolEvaluator::Create(2, Constrained);
  const Options o = Nsga2(1, 40, 40, 3);
  absl::StatusOr<Engine> engine = Engine::Create(problem, o, &pool);
  ASSERT_TRUE(engine.ok()) << engine.status();
  ASSERT_TRUE(engine->Run().ok());
  const IslandState& island = engine->state().islands[0];
  for (int i = 0; i < island.size(); ++i) {
    EXPECT_GE(island.genomes[2 * i], 0.5) << i;
    EXPECT_LT(std::abs(island.genomes[2 * i + 1]), 0.1) << i;
  }
  // Without the constraint the front reaches x < 0.5.
  Options free = o;
  free.multi_objective.objectives = [](absl::Span<const double> d, absl::Span<double> f,
                                       double& violation) {
    f[0] = d[0];
    f[1] = d[1];
    violation = 0.0;
  };
  absl::StatusOr<Engine> unconstrained = Engine::Create(problem, free, &pool);
  ASSERT_TRUE(unconstrained->Run().ok());
  const std::vector<double>& g = unconstrained->state().islands[0].genomes;
  double min_x = 1.0;
  for (size_t i = 0; i < g.size(); i += 2) min_x = std::min(min_x, g[i]);
  EXPECT_LT(min_x, 0.1);
}

TEST(Nsga2Engine, SurvivorsAreStoredFrontByFront) {
  const Problem problem = BoxProblem(30, 0.0, 1.0);
  ThreadPoolEvaluator pool = *ThreadPoolEvaluator::Create(2, Zdt1Evaluation);
  const Options o = Nsga2(1, 30, 5, 8);
  absl::StatusOr<Engine> engine = Engine::Create(problem, o, &pool);
  engine->set_observer([&](const GenerationEvent&, const State& s) {
    ASSERT_EQ(s.islands[0].size(), 30);
    const IslandObjectives f = ComputeObjectives(o.multi_objective, s.islands[0]);
    const Fronts fronts = NonDominatedSort(f.f, 2);
    EXPECT_TRUE(std::is_sorted(fronts.rank.begin(), fronts.rank.end())) << s.generation;
  });
  ASSERT_TRUE(engine->Run().ok());
}

TEST(Nsga2Engine, MigrantsAreTheFirstSlotsAndLandOnTheLast) {
  const Problem problem = BoxProblem(10, 0.0, 1.0);
  ThreadPoolEvaluator pool = *ThreadPoolEvaluator::Create(2, Zdt1Evaluation);
  Options o = Nsga2(3, 20, 6, 4);
  o.migration.interval = 3;
  o.migration.fraction = 0.2;
  absl::StatusOr<Engine> engine = Engine::Create(problem, o, &pool);
  int migrated = 0;
  engine->set_observer([&](const GenerationEvent&, const State& s) {
    for (const Migration& m : s.migrations) {
      const std::vector<uint64_t>& ids = s.islands[m.to_island].ids;
      const auto it = std::find(ids.rbegin(), ids.rend(), m.individual_id);
      ASSERT_NE(it, ids.rend());
      EXPECT_LT(it - ids.rbegin(), 4) << "a migrant replaces one of the 4 last slots";
      ++migrated;
    }
  });
  ASSERT_TRUE(engine->Run().ok());
  EXPECT_EQ(migrated, 2 * 3 * 4);  // Generations 3 and 6, 3 islands, 4 migrants each.
}

TEST(Nsga2Engine, ResumeAndScrambledEvaluationGiveTheSameRun) {
  const Problem problem = BoxProblem(12, 0.0, 1.0);
  Options o = Nsga2(3, 16, 12, 21);
  o.migration.interval = 4;
  ThreadPoolEvaluator pool = *ThreadPoolEvaluator::Create(1, Zdt1Evaluation);
  std::vector<State> history;
  absl::StatusOr<Engine> a = Engine::Create(problem, o, &pool);
  a->set_observer([&](const GenerationEvent&, const State& s) { history.push_back(s); });
  ASSERT_TRUE(a->Run().ok());
  ASSERT_EQ(history.size(), 13u);

  // Evaluates each batch in reverse order.
  class Reversed : public BatchEvaluator {
   public:
    absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                          absl::Span<Evaluation> out) override {
      for (size_t k = 0; k < out.size(); ++k) {
        const size_t i = out.size() - 1 - k;
        out[i] = Zdt1Evaluation(genomes.subspan(i * n_genes, n_genes));
      }
      return absl::OkStatus();
    }
  } reversed;
  absl::StatusOr<Engine> b = Engine::Resume(problem, o, &reversed, history[5]);
  ASSERT_TRUE(b.ok()) << b.status();
  ASSERT_TRUE(b->Run().ok());
  EXPECT_TRUE(SameState(b->state(), history.back()));
}

TEST(Nsga2Engine, OptionsThatDoNotFitAreRejected) {
  const Problem problem = BoxProblem(4, 0.0, 1.0);
  Options mixed = Nsga2(2, 10, 5, 1);
  mixed.algorithms = {Algorithm::kNsga2, Algorithm::kGa};
  EXPECT_EQ(Options::Validate(mixed, problem).message(),
            "algorithms must be all nsga2 or have none, got 1 nsga2 of 2");
  Options one = Nsga2(1, 10, 5, 1);
  one.multi_objective.count = 1;
  EXPECT_EQ(Options::Validate(one, problem).message(),
            "multi_objective must have at least 2 objectives with nsga2 islands, got 1");
  Options polish = Nsga2(1, 10, 5, 1);
  polish.polish.budget_fraction = 0.1;
  EXPECT_EQ(Options::Validate(polish, problem).message(),
            "polish.budget_fraction must be 0 with nsga2 islands, got 0.1");
  Options eta = Nsga2(1, 10, 5, 1);
  eta.multi_objective.nsga2.eta_c = -1;
  EXPECT_EQ(Options::Validate(eta, problem).message(),
            "nsga2.eta_c must be finite and > 0, got -1");
}

}  // namespace
}  // namespace pumatune::ga

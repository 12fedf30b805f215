// The engine as a dataflow (server/ga/engine.h): an island steps as soon as what it depends on is
// scored, and the run is the same whatever order its units finish in, with any migration lag.
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/ga/engine.h"
#include "server/ga/thread_pool_evaluator.h"
#include "server/ga/thread_unit_executor.h"
#include "server/ga/unit_executor.h"
#include "tests/server/ga/test_support.h"

namespace pumatune::ga {
namespace {

using testing::BoxProblem;
using testing::Rastrigin;
using testing::SameState;
using testing::WithDiagnostics;

// Runs whichever started unit a seeded generator picks, so that units finish in another order
// than they started in (as on workers of different speeds).
class ShuffledExecutor final : public UnitExecutor {
 public:
  explicit ShuffledExecutor(unsigned seed) : random_(seed) {}
  void Start(int id, Work work) override { started_.emplace_back(id, std::move(work)); }
  std::pair<int, absl::Status> Next() override {
    const size_t pick = std::uniform_int_distribution<size_t>(0, started_.size() - 1)(random_);
    std::pair<int, Work> unit = std::move(started_[pick]);
    started_.erase(started_.begin() + static_cast<std::ptrdiff_t>(pick));
    order.push_back(unit.first);
    return {unit.first, unit.second()};
  }
  void Drain() override { started_.clear(); }

  std::vector<int> order;  // Ids in the order they ran.

 private:
  std::mt19937 random_;
  std::vector<std::pair<int, Work>> started_;
};

// GA and CMA-ES islands on a 5-D Rastrigin, migrating every 3 generations both ways.
Options Archipelago(int lag) {
  Options o;
  o.seed = 7;
  o.islands = 4;
  o.population_size = 16;
  o.elite_count = 2;
  o.algorithms = {Algorithm::kGa, Algorithm::kCmaes, Algorithm::kGa, Algorithm::kCmaes};
  o.migration.interval = 3;
  o.migration.direction = MigrationDirection::kBoth;
  o.migration.lag = lag;
  o.stopping.generations = 24;
  return o;
}

ThreadPoolEvaluator Pool() {
  return *ThreadPoolEvaluator::Create(
      1, [](absl::Span<const double> g) { return WithDiagnostics(Rastrigin(g)); });
}

struct RunRecord {
  std::vector<State> history;
  Outcome outcome;
};

RunRecord RunWith(const Options& o, UnitExecutor* executor, const State* resume = nullptr) {
  ThreadPoolEvaluator pool = Pool();
  absl::StatusOr<Engine> engine =
      resume != nullptr ? Engine::Resume(BoxProblem(5, -5.12, 5.12), o, &pool, *resume)
                        : Engine::Create(BoxProblem(5, -5.12, 5.12), o, &pool);
  EXPECT_TRUE(engine.ok()) << engine.status();
  RunRecord run;
  if (!engine.ok()) return run;
  if (executor != nullptr) engine->set_executor(executor);
  engine->set_observer([&](const GenerationEvent&, const State& s) { run.history.push_back(s); });
  absl::StatusOr<Outcome> outcome = engine->Run();
  EXPECT_TRUE(outcome.ok()) << outcome.status();
  if (outcome.ok()) run.outcome = *outcome;
  return run;
}

void ExpectSameRun(const RunRecord& a, const RunRecord& b) {
  ASSERT_EQ(a.history.size(), b.history.size());
  for (size_t g = 0; g < a.history.size(); ++g) {
    EXPECT_TRUE(SameState(a.history[g], b.history[g])) << "generation " << g;
    EXPECT_EQ(a.history[g].evaluations, b.history[g].evaluations) << g;
    EXPECT_EQ(a.history[g].migrations, b.history[g].migrations) << g;
  }
  EXPECT_EQ(a.outcome.fitness, b.outcome.fitness);
  EXPECT_EQ(a.outcome.id, b.outcome.id);
  EXPECT_EQ(a.outcome.evaluations, b.outcome.evaluations);
}

TEST(Dataflow, AnyCompletionOrderGivesTheSameRunWithAnyLag) {
  for (int lag : {1, 2, 3}) {
    const RunRecord inline_run = RunWith(Archipelago(lag), nullptr);
    ASSERT_EQ(inline_run.history.size(), 25u) << lag;
    for (unsigned seed : {1u, 2u, 3u}) {
      ShuffledExecutor shuffled(seed);
      const RunRecord run = RunWith(Archipelago(lag), &shuffled);
      ExpectSameRun(inline_run, run);
      // The units did finish out of order.
      EXPECT_FALSE(std::is_sorted(shuffled.order.begin(), shuffled.order.end())) << seed;
    }
  }
}

// Units on threads: the islands' batches are evaluated at once, and the run is the same.
TEST(Dataflow, UnitsOnThreadsGiveTheSameRun) {
  for (int lag : {1, 2}) {
    const RunRecord inline_run = RunWith(Archipelago(lag), nullptr);
    for (int repeat = 0; repeat < 3; ++repeat) {
      ThreadUnitExecutor executor;
      ExpectSameRun(inline_run, RunWith(Archipelago(lag), &executor));
    }
  }
}

TEST(Dataflow, MigrantsArriveLagMinusOneGenerationsAfterTheyAreSent) {
  for (int lag : {1, 2, 3}) {
    const RunRecord run = RunWith(Archipelago(lag), nullptr);
    for (size_t g = 0; g < run.history.size(); ++g) {
      const bool receives = g >= static_cast<size_t>(lag) && (g - lag + 1) % 3 == 0;
      EXPECT_EQ(!run.history[g].migrations.empty(), receives) << "lag " << lag << " gen " << g;
      for (const Migration& m : run.history[g].migrations) EXPECT_EQ(m.generation, g);
    }
  }
  // A later arrival changes the run.
  EXPECT_NE(RunWith(Archipelago(1), nullptr).outcome.id,
            RunWith(Archipelago(3), nullptr).outcome.id);
}

TEST(Dataflow, ResumesWithTheMigrantsInFlight) {
  const Options o = Archipelago(3);
  const RunRecord full = RunWith(o, nullptr);
  // After generation 10 the outboxes of generations 9 (received at 11) are in flight.
  const State& mid = full.history[10];
  EXPECT_FALSE(mid.outboxes.empty());
  ShuffledExecutor shuffled(5);
  const RunRecord resumed = RunWith(o, &shuffled, &mid);
  ASSERT_EQ(resumed.history.size(), full.history.size() - 11);
  for (size_t g = 0; g < resumed.history.size(); ++g) {
    EXPECT_TRUE(SameState(resumed.history[g], full.history[g + 11])) << g;
  }
  EXPECT_EQ(resumed.outcome.fitness, full.outcome.fitness);
  // Without them the state cannot resume.
  State lost = mid;
  lost.outboxes.clear();
  ThreadPoolEvaluator pool = Pool();
  EXPECT_THAT(Engine::Resume(BoxProblem(5, -5.12, 5.12), o, &pool, lost).status().message(),
              ::testing::HasSubstr("outboxes must hold island 0's migrants of generation 9"));
}

TEST(Dataflow, LagIsValidated) {
  ThreadPoolEvaluator pool = Pool();
  EXPECT_THAT(Engine::Create(BoxProblem(5, -5.12, 5.12), Archipelago(0), &pool).status().message(),
              ::testing::HasSubstr("migration.lag must be in [1, 100], got 0"));
}

}  // namespace
}  // namespace pumatune::ga

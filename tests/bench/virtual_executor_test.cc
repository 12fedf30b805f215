// VirtualExecutor against schedules computed by hand: a unit's tasks released at now on W
// virtual workers (FIFO, the worker free earliest, ties by the lower index), the unit complete
// at its last task's completion, Next the smallest completion on the deciding clock (ties by
// id); and a tiny engine on it, whose run is the default executor's, bit for bit.
#include "tests/bench/virtual_executor.h"

#include <algorithm>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "server/ga/engine.h"
#include "server/ga/options.h"
#include "tests/server/ga/test_support.h"

namespace pumatune::bench {
namespace {

using Clock = VirtualExecutor::Clock;

// Scores sum x_i^2 and records one TaskCost per candidate, as bench_scaling's simulator does:
// `cost` gives a candidate's (cpu_s, steps) from its genome.
class FakeSimulator final : public ga::BatchEvaluator {
 public:
  using CostFn = std::function<std::pair<double, double>(absl::Span<const double>)>;
  explicit FakeSimulator(CostFn cost) : cost_(std::move(cost)) {}

  absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                        absl::Span<ga::Evaluation> out) override {
    for (size_t i = 0; i < out.size(); ++i) {
      const absl::Span<const double> genome = genomes.subspan(i * n_genes, n_genes);
      out[i] = ga::testing::WithDiagnostics(ga::testing::Sphere(genome));
      const auto [cpu_s, steps] = cost_(genome);
      log.push_back({out[i].fitness, cpu_s, steps});
    }
    return absl::OkStatus();
  }

  std::vector<TaskCost> log;

 private:
  CostFn cost_;
};

// Genomes of two genes that say what they cost: (cpu_s, steps).
FakeSimulator GenomeCosts() {
  return FakeSimulator([](absl::Span<const double> g) { return std::pair(g[0], g[1]); });
}

// Work that evaluates `genomes` (rows of two genes) through the executor's evaluator.
ga::UnitExecutor::Work Batch(VirtualExecutor& executor, std::vector<double> genomes) {
  return [&executor, genomes = std::move(genomes)] {
    std::vector<ga::Evaluation> out(genomes.size() / 2);
    return executor.evaluator()->Evaluate(genomes, 2, absl::MakeSpan(out));
  };
}

TEST(VirtualExecutor, AUnitCompletesAtItsLastTaskAndTiesGoToTheLowerId) {
  FakeSimulator simulator = GenomeCosts();
  VirtualExecutor executor(2, &simulator, &simulator.log);
  std::vector<TracedTask> traced;
  executor.set_on_task([&](const TracedTask& t) { traced.push_back(t); });
  // Unit 0's three tasks of 1 s: w0 [0, 1], w1 [0, 1], w0 [1, 2]; unit 1's one: w1 [1, 2].
  executor.Start(0, Batch(executor, {1, 1, 1, 1, 1, 1}));
  executor.Start(1, Batch(executor, {1, 1}));
  ASSERT_EQ(traced.size(), 4u);
  EXPECT_EQ(traced[2].cpu.worker, 0);
  EXPECT_EQ(traced[2].cpu.start, 1);
  EXPECT_EQ(traced[3].unit, 1);
  EXPECT_EQ(traced[3].cpu.worker, 1);
  EXPECT_EQ(traced[3].cpu.completion, 2);
  EXPECT_EQ(executor.now(Clock::kSteps), 0);  // work done, but no time passed yet
  // Both complete at 2: unit 0 first.
  EXPECT_EQ(executor.Next().first, 0);
  EXPECT_EQ(executor.now(Clock::kSteps), 2);
  EXPECT_EQ(executor.Next().first, 1);
  EXPECT_EQ(executor.now(Clock::kCpu), 2);
  // A batch outside any unit (the polish) is a barrier: released at 2, now 2 + 3.
  std::vector<ga::Evaluation> out(2);
  ASSERT_TRUE(executor.evaluator()->Evaluate({3, 3, 3, 3}, 2, absl::MakeSpan(out)).ok());
  EXPECT_EQ(traced.back().unit, -1);
  EXPECT_EQ(traced.back().steps.release, 2);
  EXPECT_EQ(executor.now(Clock::kSteps), 5);
  EXPECT_EQ(executor.now(Clock::kCpu), 5);
  EXPECT_EQ(executor.tasks(), 6);
  EXPECT_EQ(out[0].fitness, 18);  // the simulator's results come through
}

TEST(VirtualExecutor, TheDecidingClockOrdersTheUnitsAndTheOtherFollows) {
  for (const Clock decides : {Clock::kSteps, Clock::kCpu}) {
    FakeSimulator simulator = GenomeCosts();
    VirtualExecutor executor(2, &simulator, &simulator.log, decides);
    // On 2 workers: unit 0 (3 s, 1 step) on w0, unit 1 (1 s, 3 steps) on w1.
    executor.Start(0, Batch(executor, {3, 1}));
    executor.Start(1, Batch(executor, {1, 3}));
    const int first = executor.Next().first;
    if (decides == Clock::kSteps) {
      // Unit 0 at 1 step; the CPU clock moves to its 3 s.
      EXPECT_EQ(first, 0);
      EXPECT_EQ(executor.now(Clock::kSteps), 1);
      EXPECT_EQ(executor.now(Clock::kCpu), 3);
      // Unit 2 (1 s, 1 step) released at 1 step on w0 ([1, 2]), at 3 s on w1, free at 1 s
      // ([3, 4]).
      executor.Start(2, Batch(executor, {1, 1}));
      EXPECT_EQ(executor.Next().first, 2);
      EXPECT_EQ(executor.now(Clock::kSteps), 2);
      EXPECT_EQ(executor.now(Clock::kCpu), 4);
      EXPECT_EQ(executor.Next().first, 1);
      EXPECT_EQ(executor.now(Clock::kSteps), 3);
      EXPECT_EQ(executor.now(Clock::kCpu), 4);  // unit 1's 1 s does not take it back
    } else {
      EXPECT_EQ(first, 1);
      EXPECT_EQ(executor.now(Clock::kCpu), 1);
      EXPECT_EQ(executor.now(Clock::kSteps), 3);
      EXPECT_EQ(executor.Next().first, 0);
      EXPECT_EQ(executor.now(Clock::kCpu), 3);
      EXPECT_EQ(executor.now(Clock::kSteps), 3);
    }
  }
}

TEST(VirtualExecutor, DrainForgetsTheStartedUnitsAndCountsTheirTasksAsWasted) {
  FakeSimulator simulator = GenomeCosts();
  VirtualExecutor executor(1, &simulator, &simulator.log);
  executor.Start(0, Batch(executor, {1, 1}));
  executor.Start(1, Batch(executor, {1, 1, 1, 1}));
  EXPECT_EQ(executor.Next().first, 0);
  executor.Drain();
  EXPECT_EQ(executor.drained_units(), 1);
  EXPECT_EQ(executor.wasted_tasks(), 2);
  EXPECT_EQ(executor.now(Clock::kSteps), 1);
  // Unit 1's tasks keep the worker until 3: a later batch waits for them.
  executor.Start(2, Batch(executor, {1, 1}));
  EXPECT_EQ(executor.Next().first, 2);
  EXPECT_EQ(executor.now(Clock::kSteps), 4);
}

// One or two CMA-ES islands of lambda 4 on a 2-D box, generations 0, 1 and 2: four new
// candidates per island and generation. `interval`: migration every `interval` generations (1:
// at generations 1 and 2, so an island's next generation waits for its neighbour's; 100: never).
ga::Options Tiny(int islands, int interval) {
  ga::Options o;
  o.seed = 5;
  o.islands = islands;
  o.population_size = 4;
  o.elite_count = 1;
  o.algorithms.assign(static_cast<size_t>(islands), ga::Algorithm::kCmaes);
  o.cmaes.lambda = 4;
  o.migration.interval = interval;
  o.stopping.generations = 2;
  o.stopping.stall_generations = std::numeric_limits<int>::max();
  return o;
}

struct TinyRun {
  std::vector<double> commits;       // the virtual time of each committed generation, on the steps
                                     // clock (every clock, at 1 per candidate)
  std::vector<int64_t> evaluations;  // per generation
  std::vector<ga::State> history;
  ga::Outcome outcome;
  double makespan = 0;
};

std::pair<double, double> OneEach(absl::Span<const double>) { return {1.0, 1.0}; }

// The tiny engine at `cost` per candidate (1 s and 1 step unless told), on W workers (W = 0: the
// engine's default executor); each task into `*traced` if given.
TinyRun RunTiny(const ga::Options& o, int workers, const FakeSimulator::CostFn& cost = OneEach,
                std::vector<TracedTask>* traced = nullptr) {
  FakeSimulator simulator(cost);
  VirtualExecutor executor(std::max(workers, 1), &simulator, &simulator.log);
  if (traced != nullptr)
    executor.set_on_task([traced](const TracedTask& t) { traced->push_back(t); });
  TinyRun run;
  absl::StatusOr<ga::Engine> engine = ga::Engine::Create(
      ga::testing::BoxProblem(2, -1, 1), o,
      workers > 0 ? executor.evaluator() : static_cast<ga::BatchEvaluator*>(&simulator));
  EXPECT_TRUE(engine.ok()) << engine.status();
  if (!engine.ok()) return run;
  if (workers > 0) engine->set_executor(&executor);
  engine->set_observer([&](const ga::GenerationEvent& e, const ga::State& s) {
    run.commits.push_back(executor.now(Clock::kSteps));
    run.evaluations.push_back(e.evaluations);
    run.history.push_back(s);
  });
  absl::StatusOr<ga::Outcome> outcome = engine->Run();
  EXPECT_TRUE(outcome.ok()) << outcome.status();
  if (outcome.ok()) run.outcome = *outcome;
  run.makespan = executor.now(Clock::kSteps);
  return run;
}

using Times = std::vector<double>;

TEST(VirtualExecutor, OneIslandRunsItsGenerationsOneAfterTheOther) {
  const ga::Options o = Tiny(1, 100);
  // Four tasks of 1 s a generation: 4 s on one worker; 2 s on three (w0, w1, w2 [0, 1], then
  // w0 [1, 2]; the next generation from 2 on w1, w2, w0 [2, 3] and w1 [3, 4]); 1 s on four.
  EXPECT_EQ(RunTiny(o, 1).commits, (Times{4, 8, 12}));
  EXPECT_EQ(RunTiny(o, 3).commits, (Times{2, 4, 6}));
  EXPECT_EQ(RunTiny(o, 4).commits, (Times{1, 2, 3}));
  EXPECT_EQ(RunTiny(o, 1).evaluations, (std::vector<int64_t>{4, 4, 4}));
}

TEST(VirtualExecutor, TwoIslandsOverlapTheirGenerations) {
  // Units A0, B0, A1, ... (island, generation), started in that order by the engine.
  // One worker: all 24 tasks back to back; generation g commits when B_g completes.
  EXPECT_EQ(RunTiny(Tiny(2, 100), 1).commits, (Times{8, 16, 24}));
  // Eight workers: both islands' four tasks at once.
  EXPECT_EQ(RunTiny(Tiny(2, 100), 8).commits, (Times{1, 2, 3}));
  // Three workers, no migration: A0 w0 w1 w2 [0, 1], w0 [1, 2] (done at 2); B0 w1 w2 [1, 2],
  // w0 w1 [2, 3] (3). A1 from 2: w2 [2, 3], w0 w1 w2 [3, 4] (4). B1 from 3: w0 w1 w2 [4, 5],
  // w0 [5, 6] (6). A2 from 4: w1 w2 [5, 6], w0 w1 [6, 7] (7). B2 from 6: w2 [6, 7], w0 w1 w2
  // [7, 8] (8). The workers are never idle: 24 tasks in 8 s, where one batch of all islands per
  // generation (ceil(8 / 3) = 3 s each) would take 9.
  const TinyRun free = RunTiny(Tiny(2, 100), 3);
  EXPECT_EQ(free.commits, (Times{3, 6, 8}));
  EXPECT_EQ(free.makespan, 8);
  EXPECT_EQ(free.evaluations, (std::vector<int64_t>{8, 8, 8}));
  // Migrating at generations 1 and 2 (ring: each island takes its neighbour's migrants), A2
  // waits for B1: A2 and B2 from 6 on w1 w2 w0 [6, 7], w0 [7, 8] (8) and w1 w2 [7, 8], w0 w1
  // [8, 9] (9).
  EXPECT_EQ(RunTiny(Tiny(2, 1), 3).commits, (Times{3, 6, 9}));
}

// A unit that completes before one started earlier (on the steps clock), from the trace.
bool OutOfOrder(const std::vector<TracedTask>& traced) {
  std::map<int, double> completion;
  for (const TracedTask& t : traced) {
    completion[t.unit] = std::max(completion[t.unit], t.steps.completion);
  }
  for (auto it = completion.begin(); it != completion.end(); ++it) {
    for (auto later = std::next(it); later != completion.end(); ++later) {
      if (later->second < it->second) return true;
    }
  }
  return false;
}

TEST(VirtualExecutor, TheEngineRunsAsOnItsDefaultExecutor) {
  // Costs that differ by candidate, so that units finish in another order than they start in.
  const auto uneven = [](absl::Span<const double> g) {
    return std::pair(1 + 9 * g[0] * g[0], 1 + 9 * g[1] * g[1]);
  };
  for (const int interval : {1, 100}) {
    const TinyRun inline_run = RunTiny(Tiny(4, interval), 0);
    ASSERT_EQ(inline_run.history.size(), 3u);
    for (const int workers : {1, 3, 8, 16}) {
      std::vector<TracedTask> traced;
      const TinyRun run = RunTiny(Tiny(4, interval), workers, uneven, &traced);
      // With as many workers as two units' tasks, a short unit overtakes a long one.
      if (workers >= 8) {
        EXPECT_TRUE(OutOfOrder(traced)) << "interval " << interval << ", W " << workers;
      }
      ASSERT_EQ(run.history.size(), inline_run.history.size());
      for (size_t g = 0; g < run.history.size(); ++g) {
        EXPECT_TRUE(ga::testing::SameState(run.history[g], inline_run.history[g]))
            << "interval " << interval << ", W " << workers << ", generation " << g;
      }
      EXPECT_EQ(run.outcome.fitness, inline_run.outcome.fitness);
      EXPECT_EQ(run.outcome.id, inline_run.outcome.id);
      EXPECT_EQ(run.outcome.genome, inline_run.outcome.genome);
    }
  }
}

}  // namespace
}  // namespace pumatune::bench

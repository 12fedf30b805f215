#include "server/ga/engine.h"

#include <atomic>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/ga/fitness_cache.h"
#include "server/ga/operators/ranking.h"
#include "server/ga/population/ids.h"
#include "server/ga/thread_pool_evaluator.h"
#include "tests/server/ga/test_support.h"

namespace pumatune::ga {
namespace {

using testing::BoxProblem;
using ::testing::HasSubstr;
using testing::Rastrigin;
using testing::SameState;
using testing::ScrambledEvaluator;
using testing::WithDiagnostics;

Options SmallOptions() {
  Options o;
  o.seed = 1234;
  o.islands = 3;
  o.population_size = 20;
  o.elite_count = 3;
  o.stopping.generations = 25;
  o.migration.interval = 4;
  return o;
}

ThreadPoolEvaluator RastriginPool(int threads) {
  return *ThreadPoolEvaluator::Create(
      threads, [](absl::Span<const double> g) { return WithDiagnostics(Rastrigin(g)); });
}

// Runs to the end and returns the state after every generation.
std::vector<State> History(const Options& o, BatchEvaluator* evaluator) {
  absl::StatusOr<Engine> engine = Engine::Create(BoxProblem(4, -5.12, 5.12), o, evaluator);
  EXPECT_TRUE(engine.ok()) << engine.status();
  std::vector<State> history;
  engine->set_observer([&](const GenerationEvent&, const State& s) { history.push_back(s); });
  EXPECT_TRUE(engine->Run().ok());
  return history;
}

TEST(GaEngine, ElitesSurviveUnchangedAndChildrenStayInBounds) {
  const Problem problem = *Problem::Create({{"a", -1.0, 1.0}, {"k", 0.01, 100.0, true}});
  ThreadPoolEvaluator pool = *ThreadPoolEvaluator::Create(1, [](absl::Span<const double> g) {
    return WithDiagnostics(std::pow(g[0] - 0.3, 2) + std::pow(std::log10(g[1]) - 1.0, 2));
  });
  Options o = SmallOptions();
  o.mutation.scale = 3.0;  // Many clipped children.
  absl::StatusOr<Engine> engine = Engine::Create(problem, o, &pool);
  ASSERT_TRUE(engine.ok());
  ASSERT_TRUE(engine->Step().ok());
  for (int g = 1; g <= 10; ++g) {
    const State before = engine->state();
    ASSERT_TRUE(engine->Step().ok());
    const State& after = engine->state();
    EXPECT_EQ(after.generation, g);
    for (int k = 0; k < o.islands; ++k) {
      const IslandState& prev = before.islands[k];
      const IslandState& next = after.islands[k];
      const std::vector<int> order = SortByScore(prev.scores);
      for (int e = 0; e < o.elite_count; ++e) {
        const bool migrated_over =
            std::any_of(after.migrations.begin(), after.migrations.end(), [&](const Migration& m) {
              return m.to_island == k && m.replaced_id == prev.ids[order[e]];
            });
        if (migrated_over) continue;
        EXPECT_EQ(next.ids[e], prev.ids[order[e]]);
        EXPECT_EQ(next.scores[e], prev.scores[order[e]]);
        EXPECT_EQ(next.diagnostics[e], prev.diagnostics[order[e]]);
        EXPECT_EQ(next.genomes[2 * e], prev.genomes[2 * order[e]]);
        EXPECT_EQ(next.genomes[2 * e + 1], prev.genomes[2 * order[e] + 1]);
      }
      for (size_t i = 0; i < next.scores.size(); ++i) {
        EXPECT_GE(next.genomes[2 * i], -1.0);
        EXPECT_LE(next.genomes[2 * i], 1.0);
        EXPECT_GE(next.genomes[2 * i + 1], -2.0);  // log10 space.
        EXPECT_LE(next.genomes[2 * i + 1], 2.0);
      }
    }
  }
  const Outcome best = engine->Best(StopReason::kGenerations);
  EXPECT_GE(best.genome[1], 0.01);
  EXPECT_LE(best.genome[1], 100.0);
}

TEST(GaEngine, SameSeedSameHistoryWhateverThreadsOrCompletionOrder) {
  for (MutationKind kind : {MutationKind::kGaussian, MutationKind::kAdaptiveFeasible}) {
    Options o = SmallOptions();
    o.mutation.kind = kind;
    ThreadPoolEvaluator one = RastriginPool(1);
    ThreadPoolEvaluator four = RastriginPool(4);
    ScrambledEvaluator scrambled(Rastrigin);
    const std::vector<State> a = History(o, &one);
    const std::vector<State> b = History(o, &four);
    const std::vector<State> c = History(o, &scrambled);
    ASSERT_EQ(a.size(), 26u);
    ASSERT_EQ(b.size(), a.size());
    ASSERT_EQ(c.size(), a.size());
    for (size_t g = 0; g < a.size(); ++g) {
      EXPECT_TRUE(SameState(a[g], b[g])) << g;
      EXPECT_TRUE(SameState(a[g], c[g])) << g;
      EXPECT_EQ(a[g].evaluations, c[g].evaluations);
    }
    EXPECT_FALSE(a[8].migrations.empty());
    o.seed += 1;
    EXPECT_FALSE(SameState(History(o, &one).back(), a.back()));
  }
}

TEST(GaEngine, ResumeGivesTheSameEndResult) {
  for (MutationKind kind : {MutationKind::kGaussian, MutationKind::kAdaptiveFeasible}) {
    Options o = SmallOptions();
    o.mutation.kind = kind;
    ThreadPoolEvaluator pool = RastriginPool(2);
    const std::vector<State> full = History(o, &pool);
    for (int stored : {0, 7, 8, 24}) {
      absl::StatusOr<Engine> resumed =
          Engine::Resume(BoxProblem(4, -5.12, 5.12), o, &pool, full[stored]);
      ASSERT_TRUE(resumed.ok()) << resumed.status();
      absl::StatusOr<Outcome> out = resumed->Run();
      ASSERT_TRUE(out.ok());
      EXPECT_TRUE(SameState(resumed->state(), full.back())) << stored;
      EXPECT_EQ(resumed->state().evaluations, full.back().evaluations) << stored;
      EXPECT_EQ(out->generation, 25);
    }
  }
}

TEST(GaEngine, ResumeRejectsAMismatchedState) {
  Options o = SmallOptions();
  ThreadPoolEvaluator pool = RastriginPool(1);
  State s = History(o, &pool)[3];
  o.seed = 99;
  EXPECT_THAT(Engine::Resume(BoxProblem(4, -5.12, 5.12), o, &pool, s).status().message(),
              HasSubstr("seed must match options.seed = 99, got 1234"));
  o = SmallOptions();
  s.islands[1].scores.pop_back();
  EXPECT_THAT(Engine::Resume(BoxProblem(4, -5.12, 5.12), o, &pool, s).status().message(),
              HasSubstr("island 1 must hold 20 genomes"));
}

// Records, per batch, how many generations were committed when it was evaluated.
class CommitCountingEvaluator : public ScrambledEvaluator {
 public:
  CommitCountingEvaluator(std::function<double(absl::Span<const double>)> f,
                          const std::vector<GenerationEvent>* events)
      : ScrambledEvaluator(std::move(f)), events_(events) {}
  absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                        absl::Span<Evaluation> out) override {
    committed_before.push_back(static_cast<int>(events_->size()));
    return ScrambledEvaluator::Evaluate(genomes, n_genes, out);
  }
  std::vector<int> committed_before;

 private:
  const std::vector<GenerationEvent>* events_;
};

// Each island's cache holds its own previous population: no batch holds a genome twice, nor one
// alive on its island when it was evaluated. (Another island's living genome may be evaluated: an
// island knows only its own, so that it steps without waiting for the others.)
TEST(GaEngine, CacheNeverEvaluatesALivingGenomeAgain) {
  Options o = SmallOptions();
  o.mutation.kind = MutationKind::kAdaptiveFeasible;  // Copies parents when no trial fits.
  std::vector<GenerationEvent> events;
  CommitCountingEvaluator counting(Rastrigin, &events);
  absl::StatusOr<Engine> engine = Engine::Create(BoxProblem(4, -5.12, 5.12), o, &counting);
  ASSERT_TRUE(engine.ok());
  // Per committed generation, per island: the genomes alive.
  std::vector<std::vector<std::set<std::string>>> alive;
  engine->set_observer([&](const GenerationEvent& e, const State& s) {
    events.push_back(e);
    std::vector<std::set<std::string>>& islands = alive.emplace_back();
    for (const IslandState& island : s.islands) {
      std::set<std::string>& keys = islands.emplace_back();
      for (size_t r = 0; r < island.scores.size(); ++r) {
        keys.insert(FitnessCache::Key(absl::MakeConstSpan(island.genomes).subspan(4 * r, 4)));
      }
    }
  });
  ASSERT_TRUE(engine->Run().ok());

  // One batch per island and generation: generation 0's of N, later ones of at most N - E.
  ASSERT_EQ(counting.batch_sizes.size(), 3u * 26);
  EXPECT_EQ(counting.batch_sizes[0], 20);
  int64_t total = 0, hits = 0, evaluated = 0;
  for (size_t g = 0; g < events.size(); ++g) {
    if (g > 0) {
      EXPECT_EQ(events[g].evaluations + events[g].cache_hits, 3 * (20 - 3));
    }
    total += events[g].evaluations;
    hits += events[g].cache_hits;
  }
  size_t row = 0;
  for (size_t b = 0; b < counting.batch_sizes.size(); ++b) {
    std::set<std::string> batch;
    for (int i = 0; i < counting.batch_sizes[b]; ++i, ++row) {
      const std::string key =
          FitnessCache::Key(absl::MakeConstSpan(counting.seen).subspan(4 * row, 4));
      EXPECT_TRUE(batch.insert(key).second) << "genome twice in batch " << b;
    }
    evaluated += counting.batch_sizes[b];
    // Its island is one whose population then holds none of its genomes.
    if (const int committed = counting.committed_before[b]; committed > 0) {
      const auto none_alive = [&](const std::set<std::string>& island) {
        return std::none_of(batch.begin(), batch.end(),
                            [&](const std::string& key) { return island.contains(key); });
      };
      EXPECT_TRUE(std::any_of(alive[committed - 1].begin(), alive[committed - 1].end(), none_alive))
          << "batch " << b << " re-evaluates a genome alive on every island";
    }
  }
  EXPECT_GT(hits, 0);
  EXPECT_EQ(total, evaluated);
  EXPECT_EQ(total, engine->state().evaluations);
}

TEST(GaEngine, EventsCarryPerIslandStatistics) {
  Options o = SmallOptions();
  ThreadPoolEvaluator pool = RastriginPool(2);
  absl::StatusOr<Engine> engine = Engine::Create(BoxProblem(4, -5.12, 5.12), o, &pool);
  ASSERT_TRUE(engine.ok());
  std::vector<GenerationEvent> events;
  engine->set_observer([&](const GenerationEvent& e, const State& s) {
    events.push_back(e);
    for (int k = 0; k < o.islands; ++k) {
      const std::vector<double>& sc = s.islands[k].scores;
      EXPECT_EQ(e.islands[k].best, *std::min_element(sc.begin(), sc.end()));
      EXPECT_EQ(e.islands[k].worst, *std::max_element(sc.begin(), sc.end()));
      EXPECT_LE(e.islands[k].best, e.islands[k].mean);
      EXPECT_GE(e.islands[k].std, 0.0);
    }
    EXPECT_EQ(e.migrations, s.migrations);
  });
  ASSERT_TRUE(engine->Run().ok());
  ASSERT_EQ(events.size(), 26u);
  EXPECT_EQ(events[0].islands[2].evaluations, 20);
  EXPECT_GT(events[0].time, absl::ZeroDuration());
  EXPECT_EQ(events[4].migrations.size(), 3u * 4);  // round(0.2 * 20) per island.
  EXPECT_TRUE(events[5].migrations.empty());
}

TEST(GaEngine, StopsOnFitnessLimitStallCancellationAndTime) {
  ThreadPoolEvaluator pool = RastriginPool(1);
  Options o = SmallOptions();
  o.stopping.fitness_limit = 1e9;
  absl::StatusOr<Outcome> out = Engine::Create(BoxProblem(4, -5.12, 5.12), o, &pool)->Run();
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->reason, StopReason::kFitnessLimit);
  EXPECT_EQ(out->generation, 0);

  ThreadPoolEvaluator flat = *ThreadPoolEvaluator::Create(1, [](absl::Span<const double>) {
    return Evaluation{1.0, {}};
  });
  o = SmallOptions();
  o.stopping.generations = 1000;
  o.stopping.stall_generations = 10;
  out = Engine::Create(BoxProblem(4, -5.12, 5.12), o, &flat)->Run();
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->reason, StopReason::kStallGenerations);
  EXPECT_EQ(out->generation, 11);

  std::atomic<bool> cancel{false};
  absl::StatusOr<Engine> engine = Engine::Create(BoxProblem(4, -5.12, 5.12), o, &pool);
  engine->set_cancel([&] { return cancel.load(); });
  engine->set_observer([&](const GenerationEvent& e, const State&) {
    if (e.generation == 3) cancel = true;
  });
  out = engine->Run();
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->reason, StopReason::kCancelled);
  EXPECT_EQ(out->generation, 3);

  o.stopping.max_time = absl::Nanoseconds(1);
  out = Engine::Create(BoxProblem(4, -5.12, 5.12), o, &pool)->Run();
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->reason, StopReason::kTimeLimit);
}

TEST(GaEngine, InitialRowsSeedTheFirstIsland) {
  ThreadPoolEvaluator pool = RastriginPool(1);
  Options o = SmallOptions();
  o.initial_population = {0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0};
  absl::StatusOr<Engine> engine = Engine::Create(BoxProblem(4, -5.12, 5.12), o, &pool);
  ASSERT_TRUE(engine.ok());
  ASSERT_TRUE(engine->Step().ok());
  const IslandState& island = engine->state().islands[0];
  EXPECT_EQ(std::vector<double>(island.genomes.begin(), island.genomes.begin() + 8),
            o.initial_population);
  EXPECT_EQ(island.scores[0], 0.0);
  EXPECT_EQ(engine->Best(StopReason::kGenerations).id, MakeId(0, 0, 0));
}

class FailingEvaluator : public BatchEvaluator {
 public:
  absl::Status Evaluate(absl::Span<const double>, int, absl::Span<Evaluation> out) override {
    // Three islands, one batch each per generation: call 7 is generation 2's first, and call
    // 10 the first of its second try.
    if (++calls == 7) return absl::UnavailableError("worker pool lost");
    for (Evaluation& e : out) e = {calls == 10 ? NAN : 1.0, {}};
    return absl::OkStatus();
  }
  int calls = 0;
};

TEST(GaEngine, EvaluatorErrorsLeaveTheStateUnchanged) {
  FailingEvaluator failing;
  absl::StatusOr<Engine> engine = Engine::Create(BoxProblem(2, 0.0, 1.0), SmallOptions(), &failing);
  ASSERT_TRUE(engine.ok());
  ASSERT_TRUE(engine->Step().ok());
  ASSERT_TRUE(engine->Step().ok());
  const State before = engine->state();
  absl::Status s = engine->Step();
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(s.message(), "generation 2: worker pool lost");
  s = engine->Step();
  EXPECT_THAT(s.message(), HasSubstr("fitness must be finite, got nan"));
  EXPECT_TRUE(SameState(engine->state(), before));
  EXPECT_TRUE(engine->Step().ok());
  EXPECT_EQ(engine->state().generation, 2);
}

TEST(GaEngine, CreateRejectsBadOptions) {
  ThreadPoolEvaluator pool = RastriginPool(1);
  Options o = SmallOptions();
  o.crossover_fraction = 1.3;
  EXPECT_EQ(Engine::Create(BoxProblem(2, 0.0, 1.0), o, &pool).status().message(),
            "crossover_fraction must be in [0, 1], got 1.3");
  EXPECT_FALSE(Engine::Create(BoxProblem(2, 0.0, 1.0), SmallOptions(), nullptr).ok());
}

}  // namespace
}  // namespace pumatune::ga

#include "server/ga/engine.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_format.h"
#include "server/ga/migration.h"
#include "server/ga/operators/counts.h"
#include "server/ga/operators/creation.h"
#include "server/ga/operators/crossover.h"
#include "server/ga/operators/mutation.h"
#include "server/ga/operators/ranking.h"
#include "server/ga/operators/scaling.h"
#include "server/ga/operators/selection.h"
#include "server/ga/population/ids.h"
#include "server/ga/random.h"

namespace pumatune::ga {
namespace {

absl::Span<double> Row(IslandState& island, int slot, int n) {
  return absl::MakeSpan(island.genomes).subspan(static_cast<size_t>(slot) * n, n);
}

absl::Span<const double> Row(const IslandState& island, int slot, int n) {
  return absl::MakeConstSpan(island.genomes).subspan(static_cast<size_t>(slot) * n, n);
}

IslandState EmptyIsland(int population_size, int n_genes) {
  IslandState island;
  island.genomes.resize(static_cast<size_t>(population_size) * n_genes);
  island.scores.resize(population_size);
  island.ids.resize(population_size);
  island.diagnostics.resize(population_size);
  return island;
}

absl::Status BadState(const std::string& message) {
  return absl::InvalidArgumentError("resume state: " + message);
}

absl::Status ValidateState(const State& s, const Options& o, int n_genes) {
  if (s.seed != o.seed) {
    return BadState(absl::StrFormat("seed must match options.seed = %d, got %d", o.seed, s.seed));
  }
  if (s.generation < 0 || s.generation > kMaxGenerations) {
    return BadState(
        absl::StrFormat("generation must be in [0, %d], got %d", kMaxGenerations, s.generation));
  }
  const size_t history = static_cast<size_t>(s.generation) + 1;
  if (s.best_history.size() != history) {
    return BadState(absl::StrFormat("best_history must have generation + 1 = %d entries, got %d",
                                    history, s.best_history.size()));
  }
  if (s.islands.size() != static_cast<size_t>(o.islands)) {
    return BadState(absl::StrFormat("islands must match options.islands = %d, got %d", o.islands,
                                    s.islands.size()));
  }
  const size_t n = static_cast<size_t>(o.population_size);
  for (size_t k = 0; k < s.islands.size(); ++k) {
    const IslandState& i = s.islands[k];
    if (i.genomes.size() != n * n_genes || i.scores.size() != n || i.ids.size() != n ||
        i.diagnostics.size() != n || i.best_history.size() != history) {
      return BadState(absl::StrFormat(
          "island %d must hold %d genomes of %d genes with scores, ids, diagnostics and %d "
          "best_history entries",
          k, n, n_genes, history));
    }
    for (double v : i.scores) {
      if (!std::isfinite(v)) return BadState(absl::StrFormat("island %d has score %g", k, v));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Engine> Engine::Create(Problem problem, Options options, BatchEvaluator* evaluator) {
  if (evaluator == nullptr) return absl::InvalidArgumentError("evaluator must not be null");
  if (absl::Status s = Options::Validate(options, problem); !s.ok()) return s;
  return Engine(std::move(problem), std::move(options), evaluator);
}

absl::StatusOr<Engine> Engine::Resume(Problem problem, Options options, BatchEvaluator* evaluator,
                                      State state) {
  absl::StatusOr<Engine> engine = Create(std::move(problem), std::move(options), evaluator);
  if (!engine.ok()) return engine.status();
  if (absl::Status s = ValidateState(state, engine->options_, engine->problem_.n_genes());
      !s.ok()) {
    return s;
  }
  engine->state_ = std::move(state);
  engine->started_ = true;
  return engine;
}

Engine::Engine(Problem problem, Options options, BatchEvaluator* evaluator)
    : problem_(std::move(problem)), options_(std::move(options)), evaluator_(evaluator) {
  state_.seed = options_.seed;
}

std::vector<IslandState> Engine::InitialIslands() const {
  const int n = problem_.n_genes();
  const int pop = options_.population_size;
  const size_t given = options_.initial_population.size() / n;
  std::vector<IslandState> islands;
  for (int k = 0; k < options_.islands; ++k) {
    IslandState island = EmptyIsland(pop, n);
    Stream creation(options_.seed, k, 0, Purpose::kCreation);
    for (int i = 0; i < pop; ++i) {
      const size_t r = static_cast<size_t>(k) * pop + i;
      absl::Span<double> row = Row(island, i, n);
      if (r < given) {
        for (int j = 0; j < n; ++j) {
          row[j] = problem_.Encode(j, options_.initial_population[r * n + j]);
        }
      } else {
        UniformCreation(problem_.lb(), problem_.ub(), creation, row);
      }
      island.ids[i] = MakeId(k, 0, i);
    }
    islands.push_back(std::move(island));
  }
  return islands;
}

std::vector<IslandState> Engine::Offspring(int generation) const {
  const int n = problem_.n_genes();
  const int pop = options_.population_size;
  const ChildCounts counts = CountChildren(pop, options_.elite_count, options_.crossover_fraction);
  const uint64_t seed = options_.seed;
  std::vector<IslandState> next;
  for (int k = 0; k < options_.islands; ++k) {
    const IslandState& cur = state_.islands[k];
    IslandState island = EmptyIsland(pop, n);
    island.best_history = cur.best_history;
    const std::vector<double>& hist = cur.best_history;
    island.step_size = generation > 2 ? AdaptiveStepSize(cur.step_size, generation,
                                                         hist[generation - 1], hist[generation - 2])
                                      : 1.0;

    const std::vector<int> order = SortByScore(cur.scores);
    for (int e = 0; e < counts.elites; ++e) {
      const int src = order[e];
      std::copy_n(Row(cur, src, n).begin(), n, Row(island, e, n).begin());
      island.scores[e] = cur.scores[src];
      island.ids[e] = cur.ids[src];
      island.diagnostics[e] = cur.diagnostics[src];
    }

    const std::vector<double> expectation = RankScaling(cur.scores, counts.parents);
    Stream selection(seed, k, generation, Purpose::kSelection);
    std::vector<int> parents = StochasticUniform(expectation, counts.parents, selection.Uniform());
    Stream shuffle(seed, k, generation, Purpose::kShuffle);
    Shuffle(absl::MakeSpan(parents), shuffle);

    Stream crossover(seed, k, generation, Purpose::kCrossover);
    for (int c = 0; c < counts.crossover; ++c) {
      ScatteredCrossover(Row(cur, parents[2 * c], n), Row(cur, parents[2 * c + 1], n), crossover,
                         Row(island, counts.elites + c, n));
    }
    Stream mutation(seed, k, generation, Purpose::kMutation);
    for (int c = 0; c < counts.mutation; ++c) {
      const absl::Span<const double> parent = Row(cur, parents[2 * counts.crossover + c], n);
      const absl::Span<double> child = Row(island, counts.elites + counts.crossover + c, n);
      if (options_.mutation.kind == MutationKind::kGaussian) {
        GaussianMutation(parent, problem_.lb(), problem_.ub(), options_.mutation, generation,
                         options_.stopping.generations, mutation, child);
      } else {
        AdaptiveFeasibleMutation(parent, problem_.lb(), problem_.ub(), island.step_size, mutation,
                                 child);
      }
    }
    for (int i = counts.elites; i < pop; ++i) island.ids[i] = MakeId(k, generation, i);
    next.push_back(std::move(island));
  }
  return next;
}

absl::Status Engine::Score(const std::vector<Candidate>& candidates,
                           std::vector<IslandState>& islands, GenerationEvent& event) {
  const int n = problem_.n_genes();
  std::vector<double> batch;
  std::vector<int> batch_of(candidates.size(), -1);
  absl::flat_hash_map<std::string, int> pending;
  for (size_t c = 0; c < candidates.size(); ++c) {
    IslandState& island = islands[candidates[c].island];
    const int slot = candidates[c].slot;
    const absl::Span<const double> row = Row(island, slot, n);
    if (const Evaluation* hit = cache_.Find(row)) {
      island.scores[slot] = hit->fitness;
      island.diagnostics[slot] = hit->diagnostics;
      ++event.cache_hits;
      continue;
    }
    const auto [it, inserted] =
        pending.try_emplace(FitnessCache::Key(row), static_cast<int>(pending.size()));
    if (inserted) {
      batch.insert(batch.end(), row.begin(), row.end());
      ++event.islands[candidates[c].island].evaluations;
    } else {
      ++event.cache_hits;
    }
    batch_of[c] = it->second;
  }

  const int n_batch = static_cast<int>(pending.size());
  std::vector<Evaluation> results(n_batch);
  if (n_batch > 0) {
    std::vector<double> values(batch.size());
    problem_.DecodeRows(batch, absl::MakeSpan(values));
    const absl::Time start = absl::Now();
    absl::Status status = evaluator_->Evaluate(values, n, absl::MakeSpan(results));
    event.evaluation_time = absl::Now() - start;
    if (!status.ok()) {
      return absl::Status(status.code(),
                          absl::StrFormat("generation %d: %s", event.generation, status.message()));
    }
  }
  for (int b = 0; b < n_batch; ++b) {
    if (!std::isfinite(results[b].fitness)) {
      return absl::InternalError(
          absl::StrFormat("generation %d: fitness must be finite, got %g for batch candidate %d",
                          event.generation, results[b].fitness, b));
    }
  }
  for (size_t c = 0; c < candidates.size(); ++c) {
    if (batch_of[c] < 0) continue;
    IslandState& island = islands[candidates[c].island];
    island.scores[candidates[c].slot] = results[batch_of[c]].fitness;
    island.diagnostics[candidates[c].slot] = results[batch_of[c]].diagnostics;
  }
  for (int b = 0; b < n_batch; ++b) {
    cache_.Insert(absl::MakeConstSpan(batch).subspan(static_cast<size_t>(b) * n, n),
                  std::move(results[b]));
  }
  event.evaluations = n_batch;
  return absl::OkStatus();
}

absl::Status Engine::Step() {
  const absl::Time start = absl::Now();
  const int generation = started_ ? state_.generation + 1 : 0;
  if (generation > kMaxGenerations) {
    return absl::FailedPreconditionError(
        absl::StrFormat("generation %d exceeds the id limit %d", generation, kMaxGenerations));
  }
  std::vector<IslandState> islands = started_ ? Offspring(generation) : InitialIslands();
  cache_.Clear();
  if (started_) {
    const int n = problem_.n_genes();
    for (const IslandState& island : state_.islands) {
      for (size_t i = 0; i < island.scores.size(); ++i) {
        cache_.Insert(Row(island, static_cast<int>(i), n),
                      {island.scores[i], island.diagnostics[i]});
      }
    }
  }
  const int first_new = started_ ? options_.elite_count : 0;

  GenerationEvent event;
  event.generation = generation;
  event.islands.resize(options_.islands);
  std::vector<Candidate> candidates;
  for (int k = 0; k < options_.islands; ++k) {
    for (int i = first_new; i < options_.population_size; ++i) candidates.push_back({k, i});
  }
  if (absl::Status s = Score(candidates, islands, event); !s.ok()) return s;

  for (IslandState& island : islands) {
    island.best_history.push_back(*std::min_element(island.scores.begin(), island.scores.end()));
  }
  std::vector<Migration> migrations =
      Migrate(options_.migration, generation, problem_.n_genes(), islands);

  double best = islands[0].best_history.back();
  for (const IslandState& island : islands) best = std::min(best, island.best_history.back());
  for (size_t k = 0; k < islands.size(); ++k) {
    const int evaluations = event.islands[k].evaluations;
    event.islands[k] = ComputeIslandStats(islands[k].scores, evaluations);
  }
  state_.generation = generation;
  state_.islands = std::move(islands);
  state_.best_history.push_back(best);
  state_.migrations = std::move(migrations);
  state_.evaluations += event.evaluations;
  event.migrations = state_.migrations;
  event.time = absl::Now() - start;
  state_.elapsed += event.time;
  started_ = true;
  if (observer_) observer_(event, state_);
  return absl::OkStatus();
}

std::optional<StopReason> Engine::ShouldStop() const {
  if (!started_) return std::nullopt;
  return CheckStop(options_.stopping, state_, cancel_ && cancel_());
}

absl::StatusOr<Outcome> Engine::Run() {
  if (!started_) {
    if (cancel_ && cancel_()) {
      return absl::CancelledError("cancelled before the initial population was evaluated");
    }
    if (absl::Status s = Step(); !s.ok()) return s;
  }
  while (true) {
    if (std::optional<StopReason> reason = ShouldStop()) return Best(*reason);
    if (absl::Status s = Step(); !s.ok()) return s;
  }
}

Outcome Engine::Best(StopReason reason) const {
  assert(started_);
  const int n = problem_.n_genes();
  Outcome out;
  out.reason = reason;
  out.generation = state_.generation;
  out.evaluations = state_.evaluations;
  int best_slot = 0;
  out.fitness = state_.islands[0].scores[0];
  for (size_t k = 0; k < state_.islands.size(); ++k) {
    const std::vector<double>& scores = state_.islands[k].scores;
    for (size_t i = 0; i < scores.size(); ++i) {
      if (scores[i] < out.fitness) {
        out.fitness = scores[i];
        out.island = static_cast<int>(k);
        best_slot = static_cast<int>(i);
      }
    }
  }
  const IslandState& island = state_.islands[out.island];
  out.id = island.ids[best_slot];
  out.diagnostics = island.diagnostics[best_slot];
  out.genome.resize(n);
  problem_.DecodeRows(Row(island, best_slot, n), absl::MakeSpan(out.genome));
  return out;
}

}  // namespace pumatune::ga

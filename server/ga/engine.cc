#include "server/ga/engine.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_format.h"
#include "server/ga/cmaes_island.h"
#include "server/ga/ga_island.h"
#include "server/ga/hybrid_polish.h"
#include "server/ga/migration.h"
#include "server/ga/nsga2_island.h"
#include "server/ga/operators/creation.h"
#include "server/ga/operators/ranking.h"
#include "server/ga/population/ids.h"
#include "server/ga/population/rows.h"
#include "server/ga/random.h"
#include "server/ga/trusted_slots.h"

namespace pumatune::ga {
namespace {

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
  if (s.polish && (s.polish->island < 0 || s.polish->island >= o.islands ||
                   s.polish->search.center.size() != static_cast<size_t>(n_genes))) {
    return BadState(absl::StrFormat("polish must be on one of the %d islands with %d genes",
                                    o.islands, n_genes));
  }
  for (size_t k = 0; k < s.islands.size(); ++k) {
    const IslandState& i = s.islands[k];
    const bool cmaes = o.algorithm(static_cast<int>(k)) == Algorithm::kCmaes;
    if (cmaes != i.cmaes.has_value()) {
      return BadState(
          absl::StrFormat("island %d must %s a CMA-ES state", k, cmaes ? "have" : "not have"));
    }
    const size_t n = cmaes && s.generation > 0 ? static_cast<size_t>(i.cmaes->lambda) + 1
                                               : static_cast<size_t>(o.population_size);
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

std::vector<Engine::Offspring> Engine::InitialIslands() const {
  const int n = problem_.n_genes();
  const int pop = options_.population_size;
  const size_t given = options_.initial_population.size() / n;
  std::vector<Offspring> islands;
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
    islands.push_back({std::move(island), 0, pop, {}});
  }
  return islands;
}

std::vector<Engine::Offspring> Engine::NextIslands(int generation) const {
  std::vector<Offspring> next;
  for (int k = 0; k < options_.islands; ++k) {
    const IslandState& cur = state_.islands[k];
    if (options_.algorithm(k) == Algorithm::kGa) {
      next.push_back({GaOffspring(problem_, options_, cur, k, generation),
                      options_.elite_count,
                      options_.population_size,
                      {}});
    } else if (options_.algorithm(k) == Algorithm::kNsga2) {
      next.push_back(
          {Nsga2Offspring(problem_, options_, cur, k, generation), cur.size(), 2 * cur.size(), {}});
    } else {
      CmaesOffspring o = CmaesIslandOffspring(problem_, options_, cur, k, generation);
      const int lambda = o.island.size() - 1;
      next.push_back({std::move(o.island), 0, lambda, std::move(o.repaired)});
    }
  }
  return next;
}

absl::Status Engine::Score(const std::vector<Candidate>& candidates,
                           std::vector<IslandState>& islands, GenerationEvent& event,
                           const TrustedFn& trusted) {
  Batch batch = Gather(candidates, islands, event);
  const int n_batch = static_cast<int>(batch.results.size());
  if (n_batch > 0) {
    std::vector<double> values(batch.genomes.size());
    problem_.DecodeRows(batch.genomes, absl::MakeSpan(values));
    const absl::Time start = absl::Now();
    absl::Status status =
        evaluator_->Evaluate(values, problem_.n_genes(), absl::MakeSpan(batch.results));
    event.evaluation_time = absl::Now() - start;
    if (!status.ok()) {
      return absl::Status(status.code(),
                          absl::StrFormat("generation %d: %s", event.generation, status.message()));
    }
  }
  if (absl::Status s = Apply(batch, candidates, islands, event.generation); !s.ok()) return s;
  if (absl::Status s = VerifyTrusted(batch, candidates, islands, event.generation, trusted);
      !s.ok()) {
    return s;
  }
  const int n = problem_.n_genes();
  for (int b = 0; b < n_batch; ++b) {
    cache_.Insert(absl::MakeConstSpan(batch.genomes).subspan(static_cast<size_t>(b) * n, n),
                  std::move(batch.results[b]));
  }
  event.evaluations = n_batch;
  return absl::OkStatus();
}

Engine::Batch Engine::Gather(const std::vector<Candidate>& candidates,
                             std::vector<IslandState>& islands, GenerationEvent& event) const {
  const int n = problem_.n_genes();
  Batch batch;
  batch.of.assign(candidates.size(), -1);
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
      batch.genomes.insert(batch.genomes.end(), row.begin(), row.end());
      ++event.islands[candidates[c].island].evaluations;
    } else {
      ++event.cache_hits;
    }
    batch.of[c] = it->second;
  }
  batch.results.resize(pending.size());
  return batch;
}

absl::Status Engine::Apply(const Batch& batch, const std::vector<Candidate>& candidates,
                           std::vector<IslandState>& islands, int generation) const {
  for (size_t b = 0; b < batch.results.size(); ++b) {
    if (!std::isfinite(batch.results[b].fitness)) {
      return absl::InternalError(
          absl::StrFormat("generation %d: fitness must be finite, got %g for batch candidate %d",
                          generation, batch.results[b].fitness, b));
    }
  }
  for (size_t c = 0; c < candidates.size(); ++c) {
    if (batch.of[c] < 0) continue;
    IslandState& island = islands[candidates[c].island];
    island.scores[candidates[c].slot] = batch.results[batch.of[c]].fitness;
    island.diagnostics[candidates[c].slot] = batch.results[batch.of[c]].diagnostics;
  }
  return absl::OkStatus();
}

// A corrected result can move other candidates into the trusted ranks, so the trusted set is
// recomputed until every candidate in it has been confirmed.
absl::Status Engine::VerifyTrusted(Batch& batch, const std::vector<Candidate>& candidates,
                                   std::vector<IslandState>& islands, int generation,
                                   const TrustedFn& trusted) {
  const int n_batch = static_cast<int>(batch.results.size());
  std::vector<bool> confirmed(n_batch, false);
  while (options_.verify != VerifyPolicy::kNone && n_batch > 0) {
    std::vector<int> must;
    if (options_.verify == VerifyPolicy::kAll) {
      must.resize(candidates.size());
      std::iota(must.begin(), must.end(), 0);
    } else {
      must = trusted(islands);
    }
    std::vector<int> which;
    for (int c : must) {
      const int b = batch.of[c];
      if (b < 0 || confirmed[b]) continue;
      confirmed[b] = true;
      which.push_back(b);
    }
    if (which.empty()) break;
    std::sort(which.begin(), which.end());
    if (absl::Status s = evaluator_->Verify(which, absl::MakeSpan(batch.results)); !s.ok()) {
      return absl::Status(s.code(),
                          absl::StrFormat("generation %d: verifying: %s", generation, s.message()));
    }
    if (absl::Status s = Apply(batch, candidates, islands, generation); !s.ok()) return s;
  }
  return absl::OkStatus();
}

void Engine::CacheCurrent() {
  cache_.Clear();
  if (!started_) return;
  const int n = problem_.n_genes();
  for (const IslandState& island : state_.islands) {
    for (int i = 0; i < island.size(); ++i) {
      cache_.Insert(Row(island, i, n), {island.scores[i], island.diagnostics[i]});
    }
  }
}

void Engine::Commit(int generation, std::vector<IslandState> islands,
                    std::vector<Migration> migrations, std::optional<PolishState> polish,
                    GenerationEvent& event, absl::Time start) {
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
  state_.polish = std::move(polish);
  state_.evaluations += event.evaluations;
  event.migrations = state_.migrations;
  event.time = absl::Now() - start;
  state_.elapsed += event.time;
  started_ = true;
  if (observer_) observer_(event, state_);
}

absl::Status Engine::Step() {
  const absl::Time start = absl::Now();
  const int generation = started_ ? state_.generation + 1 : 0;
  if (generation > kMaxGenerations) {
    return absl::FailedPreconditionError(
        absl::StrFormat("generation %d exceeds the id limit %d", generation, kMaxGenerations));
  }
  if (state_.polish) return PolishStep(generation, *state_.polish, start);
  if (started_) {
    if (std::optional<StopReason> reason = CheckStop(options_.stopping, state_, false);
        reason && PolishFollows(options_.polish, *reason)) {
      return PolishStep(generation, StartPolish(problem_, options_.polish, state_, *reason), start);
    }
  }
  std::vector<Offspring> next = started_ ? NextIslands(generation) : InitialIslands();
  CacheCurrent();

  GenerationEvent event;
  event.generation = generation;
  event.islands.resize(options_.islands);
  std::vector<Candidate> candidates;
  std::vector<IslandState> islands;
  for (int k = 0; k < options_.islands; ++k) {
    for (int i = next[k].first_new; i < next[k].end_new; ++i) candidates.push_back({k, i});
    islands.push_back(std::move(next[k].island));
  }
  const auto trusted = [&](const std::vector<IslandState>& scored) {
    std::vector<int> must;
    size_t first = 0;  // candidates are in island order
    for (int k = 0; k < options_.islands; ++k) {
      const size_t end = first + (next[k].end_new - next[k].first_new);
      for (int slot : TrustedSlots(options_, k, generation, scored[k])) {
        if (slot >= next[k].first_new && slot < next[k].end_new) {
          must.push_back(static_cast<int>(first) + slot - next[k].first_new);
        }
      }
      first = end;
    }
    return must;
  };
  if (absl::Status s = Score(candidates, islands, event, trusted); !s.ok()) return s;

  for (IslandState& island : islands) {
    island.best_history.push_back(*std::min_element(island.scores.begin(), island.scores.end()));
  }
  const bool ranked = options_.multi_objective_islands();
  if (ranked) {
    for (IslandState& island : islands) TellNsga2Island(options_, island);
  }
  std::vector<Migration> migrations =
      Migrate(options_.migration, generation, problem_.n_genes(), islands, ranked);
  for (int k = 0; k < options_.islands; ++k) {
    if (options_.algorithm(k) != Algorithm::kCmaes) continue;
    if (generation == 0) {
      StartCmaesIsland(problem_, options_, islands[k]);
    } else {
      TellCmaesIsland(problem_, k, generation, next[k].repaired, islands[k]);
    }
  }
  Commit(generation, std::move(islands), std::move(migrations), std::nullopt, event, start);
  return absl::OkStatus();
}

absl::Status Engine::PolishStep(int generation, PolishState polish, absl::Time start) {
  const int n = problem_.n_genes();
  const int k_islands = options_.islands;
  const polish::PatternSearchOptions search = PatternOptions(options_.polish, polish.budget);
  const std::vector<double> u = polish::Poll(search, polish.search);
  const int k = static_cast<int>(u.size()) / n;
  IslandState polled = EmptyIsland(k, n);
  FromUnit(problem_, u, absl::MakeSpan(polled.genomes));
  for (int i = 0; i < k; ++i) polled.ids[i] = MakeId(polish.island, generation, i);
  CacheCurrent();

  // The polled points are scored as an extra island, then leave it.
  GenerationEvent event;
  event.generation = generation;
  event.islands.resize(k_islands + 1);
  std::vector<IslandState> islands = state_.islands;
  islands.push_back(std::move(polled));
  std::vector<Candidate> candidates;
  for (int i = 0; i < k; ++i) candidates.push_back({k_islands, i});
  // The point the pattern search accepts may become the job's best.
  const auto trusted = [&](const std::vector<IslandState>& scored) {
    const int accepted = polish::Advance(search, polish.search, u, scored.back().scores).accepted;
    return accepted >= 0 ? std::vector<int>{accepted} : std::vector<int>{};
  };
  if (absl::Status s = Score(candidates, islands, event, trusted); !s.ok()) return s;
  polled = std::move(islands.back());
  islands.pop_back();
  event.islands[polish.island].evaluations = event.islands[k_islands].evaluations;
  event.islands.pop_back();

  polish.search = polish::Advance(search, polish.search, u, polled.scores);
  if (polish.search.accepted >= 0) {
    IslandState& island = islands[polish.island];
    const int worst = SortByScore(island.scores).back();
    CopyIndividual(polled, polish.search.accepted, island, worst, n);
  }
  for (IslandState& island : islands) {
    island.best_history.push_back(*std::min_element(island.scores.begin(), island.scores.end()));
  }
  Commit(generation, std::move(islands), {}, std::move(polish), event, start);
  return absl::OkStatus();
}

std::optional<StopReason> Engine::ShouldStop() const {
  if (!started_) return std::nullopt;
  const bool cancelled = cancel_ && cancel_();
  if (!state_.polish) {
    const std::optional<StopReason> reason = CheckStop(options_.stopping, state_, cancelled);
    if (reason && PolishFollows(options_.polish, *reason)) return std::nullopt;
    return reason;
  }
  if (cancelled) return StopReason::kCancelled;
  if (state_.elapsed >= options_.stopping.max_time) return StopReason::kTimeLimit;
  if (state_.polish->search.done) return state_.polish->reason;
  return std::nullopt;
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

#include "server/ga/engine.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_format.h"
#include "server/ga/hybrid_polish.h"
#include "server/ga/island_algorithms.h"
#include "server/ga/migration.h"
#include "server/ga/operators/creation.h"
#include "server/ga/operators/ranking.h"
#include "server/ga/population/ids.h"
#include "server/ga/population/rows.h"
#include "server/ga/random.h"
#include "server/ga/scoring.h"
#include "server/ga/unit_box.h"

namespace pumatune::ga {
namespace {

absl::Status BadState(const std::string& message) {
  return absl::InvalidArgumentError("resume state: " + message);
}

absl::Status ValidateState(const State& s, const Options& o, int n_genes,
                           const std::vector<std::unique_ptr<const IslandAlgorithm>>& algorithms) {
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
  // With a lag L > 1 the receivers of later generations take what was sent after generation
  // - L + 1: every island's outbox of each such migration generation.
  for (int sent = s.generation - o.migration.lag + 2; sent <= s.generation; ++sent) {
    if (!SendsAt(o.migration, o.islands, sent)) continue;
    for (int k = 0; k < o.islands; ++k) {
      const bool found = std::any_of(s.outboxes.begin(), s.outboxes.end(), [&](const Outbox& b) {
        return b.island == k && b.generation == sent &&
               b.best.genomes.size() == static_cast<size_t>(b.best.size()) * n_genes;
      });
      if (!found) {
        return BadState(absl::StrFormat(
            "outboxes must hold island %d's migrants of generation %d (migration.lag %d)", k, sent,
            o.migration.lag));
      }
    }
  }
  for (size_t k = 0; k < s.islands.size(); ++k) {
    const IslandState& i = s.islands[k];
    const IslandAlgorithm& algorithm = *algorithms[k];
    if (absl::Status status = algorithm.CheckState(i, static_cast<int>(k)); !status.ok()) {
      return BadState(std::string(status.message()));
    }
    const size_t n = static_cast<size_t>(algorithm.Size(i, s.generation));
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
  if (absl::Status s =
          ValidateState(state, *engine->options_, engine->problem_->n_genes(), engine->algorithms_);
      !s.ok()) {
    return s;
  }
  engine->state_ = std::move(state);
  engine->started_ = true;
  engine->Drain();  // outboxes_ from the state's
  return engine;
}

Engine::Engine(Problem problem, Options options, BatchEvaluator* evaluator)
    : problem_(std::make_shared<const Problem>(std::move(problem))),
      options_(std::make_shared<const Options>(std::move(options))),
      evaluator_(evaluator),
      inline_(std::make_unique<InlineExecutor>()),
      executor_(inline_.get()),
      busy_(options_->islands, false),
      progress_(options_->islands) {
  for (int k = 0; k < options_->islands; ++k) {
    algorithms_.push_back(MakeIslandAlgorithm(options_->algorithm(k), problem_, options_));
  }
  state_.seed = options_->seed;
}

Engine::~Engine() {
  if (!units_.empty()) executor_->Drain();  // a moved-from engine has none
}

IslandOffspring Engine::InitialIsland(int k) const {
  const int n = problem_->n_genes();
  const int pop = options_->population_size;
  const size_t given = options_->initial_population.size() / n;
  IslandState island = EmptyIsland(pop, n);
  Stream creation(options_->seed, k, 0, Purpose::kCreation);
  for (int i = 0; i < pop; ++i) {
    const size_t r = static_cast<size_t>(k) * pop + i;
    absl::Span<double> row = Row(island, i, n);
    if (r < given) {
      for (int j = 0; j < n; ++j) {
        row[j] = problem_->Encode(j, options_->initial_population[r * n + j]);
      }
    } else {
      UniformCreation(problem_->lb(), problem_->ub(), creation, row);
    }
    island.ids[i] = MakeId(k, 0, i);
  }
  return {std::move(island), 0, pop};
}

int Engine::Latest(int k) const {
  const auto& progress = progress_[k];
  for (auto it = progress.rbegin(); it != progress.rend(); ++it) {
    if (it->second.committed) return it->first;
  }
  return started_ ? state_.generation : -1;
}

const IslandState& Engine::Committed(int k, int generation) const {
  return started_ && generation == state_.generation ? state_.islands[k]
                                                     : *progress_[k].at(generation).committed;
}

void Engine::Launch() {
  const int global = started_ ? state_.generation : -1;
  for (int k = 0; k < options_->islands; ++k) {
    const int g = Latest(k) + 1;
    // Busy, or scored and waiting for its migrants.
    if (busy_[k] || progress_[k].contains(g)) continue;
    // The run's next generation is always started; later ones only as far as they may count.
    if (g > global + 1 && (g > global + kMaxLead || g > options_->stopping.generations)) continue;
    auto unit = std::make_unique<Unit>();
    unit->island = k;
    unit->generation = g;
    unit->event.generation = g;
    unit->event.islands.resize(1);
    if (g == 0) {
      unit->next = InitialIsland(k);
    } else {
      const IslandState& cur = Committed(k, g - 1);
      unit->next = algorithms_[k]->Next(cur, k, g);
      // The island's previous population: its elites, migrants and copies are not evaluated
      // again (SPEC 5.6).
      const int n = problem_->n_genes();
      for (int i = 0; i < cur.size(); ++i) {
        unit->cache.Insert(Row(cur, i, n), {cur.scores[i], cur.diagnostics[i]});
      }
    }
    unit->session = evaluator_->NewSession();
    Unit* u = unit.get();
    BatchEvaluator* evaluator = u->session != nullptr ? u->session.get() : evaluator_;
    const int id = next_unit_++;
    units_.emplace(id, std::move(unit));
    busy_[k] = true;
    executor_->Start(
        id, [u, problem = problem_, options = options_, algorithm = algorithms_[k].get(),
             evaluator] { return ScoreUnit(*problem, *options, *algorithm, *evaluator, *u); });
  }
}

absl::Status Engine::ScoreUnit(const Problem& problem, const Options& options,
                               const IslandAlgorithm& algorithm, BatchEvaluator& evaluator,
                               Unit& unit) {
  const IslandOffspring& next = unit.next;
  std::vector<Candidate> candidates;
  for (int i = next.first_new; i < next.end_new; ++i) candidates.push_back({0, i});
  std::vector<IslandState> islands;
  islands.push_back(std::move(unit.next.island));
  const auto trusted = [&](const std::vector<IslandState>& scored) {
    std::vector<int> must;
    for (int slot : algorithm.Trusted(scored[0], unit.island, unit.generation)) {
      if (slot >= next.first_new && slot < next.end_new) must.push_back(slot - next.first_new);
    }
    return must;
  };
  if (absl::Status s = Score(problem, options.verify, evaluator, unit.cache, candidates, islands,
                             unit.event, trusted);
      !s.ok()) {
    return s;
  }
  IslandState& island = islands[0];
  island.best_history.push_back(*std::min_element(island.scores.begin(), island.scores.end()));
  algorithm.Scored(island);
  unit.scored = std::move(island);
  return absl::OkStatus();
}

void Engine::Land(Unit& unit) {
  const int k = unit.island, g = unit.generation;
  busy_[k] = false;
  Progress& p = progress_[k][g];
  p.evaluations = unit.event.islands[0].evaluations;
  p.cache_hits = unit.event.cache_hits;
  p.evaluation_time = unit.event.evaluation_time;
  if (SendsAt(options_->migration, options_->islands, g)) {
    outboxes_[{k, g}] = FillOutbox(options_->migration, problem_->n_genes(), k, g, unit.scored,
                                   algorithms_[k]->ranked());
  }
  p.scored = std::move(unit.scored);
  TryCommit(k, g);
  // The islands that take this generation's migrants now, or `lag` - 1 generations later.
  if (SendsAt(options_->migration, options_->islands, g)) {
    for (int to = 0; to < options_->islands; ++to) {
      const std::vector<int> sources = MigrationSources(options_->migration, to, options_->islands);
      if (std::find(sources.begin(), sources.end(), k) != sources.end()) {
        TryCommit(to, g + options_->migration.lag - 1);
      }
    }
  }
}

void Engine::TryCommit(int k, int generation) {
  const auto it = progress_[k].find(generation);
  if (it == progress_[k].end() || !it->second.scored) return;
  Progress& p = it->second;
  const MigrationOptions& migration = options_->migration;
  const int sent = generation - migration.lag + 1;
  std::vector<const Outbox*> sources;
  if (SendsAt(migration, options_->islands, sent)) {
    for (int from : MigrationSources(migration, k, options_->islands)) {
      const auto outbox = outboxes_.find({from, sent});
      if (outbox == outboxes_.end()) return;  // not yet scored
      sources.push_back(&outbox->second);
    }
  }
  IslandState island = *std::move(p.scored);
  p.scored.reset();
  p.migrations = MigrateInto(migration, generation, problem_->n_genes(), k, sources, island,
                             algorithms_[k]->ranked());
  algorithms_[k]->Migrated(island, k, generation);
  p.committed = std::move(island);
}

bool Engine::CommitGlobal(absl::Time start) {
  const int generation = started_ ? state_.generation + 1 : 0;
  for (int k = 0; k < options_->islands; ++k) {
    const auto it = progress_[k].find(generation);
    if (it == progress_[k].end() || !it->second.committed) return false;
  }
  GenerationEvent event;
  event.generation = generation;
  event.islands.resize(options_->islands);
  std::vector<IslandState> islands;
  std::vector<Migration> migrations;
  for (int k = 0; k < options_->islands; ++k) {
    auto node = progress_[k].extract(generation);
    Progress& p = node.mapped();
    event.islands[k].evaluations = p.evaluations;
    event.evaluations += p.evaluations;
    event.cache_hits += p.cache_hits;
    event.evaluation_time += p.evaluation_time;
    migrations.insert(migrations.end(), p.migrations.begin(), p.migrations.end());
    islands.push_back(*std::move(p.committed));
  }
  // Receivers of generations after this one take what was sent after generation - lag + 1.
  const int oldest = generation - options_->migration.lag + 2;
  std::erase_if(outboxes_, [&](const auto& entry) { return entry.first.second < oldest; });
  state_.outboxes.clear();
  for (const auto& [key, outbox] : outboxes_) {
    if (key.second <= generation) state_.outboxes.push_back(outbox);
  }
  Commit(generation, std::move(islands), std::move(migrations), std::nullopt, event, start);
  return true;
}

void Engine::Drain() {
  executor_->Drain();
  units_.clear();
  for (auto& progress : progress_) progress.clear();
  std::fill(busy_.begin(), busy_.end(), false);
  outboxes_.clear();
  for (const Outbox& outbox : state_.outboxes)
    outboxes_[{outbox.island, outbox.generation}] = outbox;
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
    if (std::optional<StopReason> reason = CheckStop(options_->stopping, state_, false);
        reason && PolishFollows(options_->polish, *reason)) {
      Drain();
      return PolishStep(generation, StartPolish(*problem_, options_->polish, state_, *reason),
                        start);
    }
  }
  while (!CommitGlobal(start)) {
    Launch();
    if (units_.empty()) {
      return absl::InternalError(absl::StrFormat("generation %d has nothing to run", generation));
    }
    auto [id, status] = executor_->Next();
    auto node = units_.extract(id);
    if (!status.ok()) {
      Drain();
      return status;
    }
    Land(*node.mapped());
  }
  return absl::OkStatus();
}

void Engine::CacheCurrent() {
  cache_.Clear();
  if (!started_) return;
  const int n = problem_->n_genes();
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

absl::Status Engine::PolishStep(int generation, PolishState polish, absl::Time start) {
  const int n = problem_->n_genes();
  const int k_islands = options_->islands;
  const polish::PatternSearchOptions search = PatternOptions(options_->polish, polish.budget);
  const std::vector<double> u = polish::Poll(search, polish.search);
  const int k = static_cast<int>(u.size()) / n;
  IslandState polled = EmptyIsland(k, n);
  FromUnit(*problem_, u, absl::MakeSpan(polled.genomes));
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
  if (absl::Status s = Score(*problem_, options_->verify, *evaluator_, cache_, candidates, islands,
                             event, trusted);
      !s.ok()) {
    return s;
  }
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
    const std::optional<StopReason> reason = CheckStop(options_->stopping, state_, cancelled);
    if (reason && PolishFollows(options_->polish, *reason)) return std::nullopt;
    return reason;
  }
  if (cancelled) return StopReason::kCancelled;
  if (state_.elapsed >= options_->stopping.max_time) return StopReason::kTimeLimit;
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
    if (std::optional<StopReason> reason = ShouldStop()) {
      Drain();
      return Best(*reason);
    }
    if (absl::Status s = Step(); !s.ok()) return s;
  }
}

Outcome Engine::Best(StopReason reason) const {
  assert(started_);
  const int n = problem_->n_genes();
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
  problem_->DecodeRows(Row(island, best_slot, n), absl::MakeSpan(out.genome));
  return out;
}

}  // namespace pumatune::ga

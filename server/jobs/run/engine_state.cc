#include "server/jobs/run/engine_state.h"

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/ga/hybrid_polish.h"
#include "server/ga/island_algorithms.h"
#include "server/ga/migration.h"

namespace pumatune::server {

GenerationRows ToRows(int64_t job_id, const ga::GenerationEvent& event, const ga::State& state,
                      int n_genes) {
  GenerationRows rows;
  v1::GenerationRecord& record = rows.record;
  record.set_job_id(job_id);
  record.set_generation(event.generation);
  record.set_evaluations(event.evaluations);
  for (size_t k = 0; k < state.islands.size(); ++k) {
    const ga::IslandState& island = state.islands[k];
    const ga::IslandStats& stats = event.islands[k];
    v1::IslandStats* s = record.add_islands();
    s->set_island(k);
    s->set_best(stats.best);
    s->set_mean(stats.mean);
    s->set_worst(stats.worst);
    s->set_std(stats.std);
    s->set_evaluations(stats.evaluations);
    s->set_wall_time_s(absl::ToDoubleSeconds(event.time));
    s->set_best_before_migration(island.best_history.back());
    s->set_step_size(island.step_size);
    if (island.algorithm) {
      const std::vector<double> packed = island.algorithm->Pack();
      s->mutable_algorithm_state()->Add(packed.begin(), packed.end());
    }
    if (state.polish && state.polish->island == static_cast<int>(k)) {
      const std::vector<double> packed = ga::PackPolish(*state.polish);
      s->mutable_polish_state()->Add(packed.begin(), packed.end());
    }
    for (size_t slot = 0; slot < island.scores.size(); ++slot) {
      v1::Individual& ind = rows.individuals.emplace_back();
      ind.set_id(island.ids[slot]);
      ind.set_island(k);
      ind.set_slot(slot);
      ind.set_generation(event.generation);
      ind.mutable_genome()->Add(island.genomes.begin() + slot * n_genes,
                                island.genomes.begin() + (slot + 1) * n_genes);
      ind.set_fitness(island.scores[slot]);
      ind.mutable_diagnostics()->Add(island.diagnostics[slot].begin(),
                                     island.diagnostics[slot].end());
    }
  }
  // The migrants sent this generation that arrive later (a lag of 2 or more).
  for (const ga::Outbox& outbox : state.outboxes) {
    if (outbox.generation != event.generation) continue;
    const std::vector<double> packed = ga::PackOutbox(outbox, n_genes);
    record.mutable_islands(outbox.island)->mutable_outbox()->Add(packed.begin(), packed.end());
  }
  for (const ga::Migration& m : state.migrations) {
    v1::MigrationRecord* r = record.add_migrations();
    r->set_generation(m.generation);
    r->set_from_island(m.from_island);
    r->set_to_island(m.to_island);
    r->set_individual_id(m.individual_id);
    r->set_replaced_id(m.replaced_id);
  }
  return rows;
}

absl::StatusOr<ga::State> FromRows(const ga::Options& options, int n_genes,
                                   absl::Span<const v1::GenerationRecord> records,
                                   absl::Span<const v1::Individual> individuals) {
  if (records.empty()) return absl::InvalidArgumentError("resume: no committed generation");
  const int K = options.islands;
  ga::State state;
  state.seed = options.seed;
  state.generation = static_cast<int>(records.back().generation());
  state.islands.resize(K);
  for (size_t g = 0; g < records.size(); ++g) {
    const v1::GenerationRecord& r = records[g];
    if (r.generation() != g || r.islands_size() != K) {
      return absl::DataLossError(
          absl::StrFormat("resume: generation %d is stored as %d with %d islands", g,
                          r.generation(), r.islands_size()));
    }
    double best = r.islands(0).best_before_migration();
    for (int k = 0; k < K; ++k) {
      state.islands[k].best_history.push_back(r.islands(k).best_before_migration());
      best = std::min(best, r.islands(k).best_before_migration());
    }
    state.best_history.push_back(best);
    state.evaluations += static_cast<int64_t>(r.evaluations());
    state.elapsed += absl::Seconds(r.islands(0).wall_time_s());
  }
  std::vector<int> sizes(K, 0);
  for (const v1::Individual& ind : individuals) {
    if (ind.island() >= static_cast<uint32_t>(K)) {
      return absl::DataLossError(absl::StrFormat("resume: individual %d is on island %d of %d",
                                                 ind.id(), ind.island(), K));
    }
    ++sizes[ind.island()];
  }
  for (int k = 0; k < K; ++k) {
    ga::IslandState& island = state.islands[k];
    const v1::IslandStats& stats = records.back().islands(k);
    island.step_size = stats.step_size();
    if (!stats.algorithm_state().empty()) {
      absl::StatusOr<std::shared_ptr<const ga::AlgorithmState>> algorithm =
          ga::UnpackAlgorithmState(options.algorithm(k), stats.algorithm_state(), n_genes);
      if (!algorithm.ok()) {
        return absl::DataLossError(absl::StrFormat("resume: island %d's algorithm state: %s", k,
                                                   algorithm.status().message()));
      }
      island.algorithm = *std::move(algorithm);
    }
    if (!stats.polish_state().empty()) {
      absl::StatusOr<ga::PolishState> polish = ga::UnpackPolish(stats.polish_state(), n_genes);
      if (!polish.ok() || polish->island != k || state.polish) {
        return absl::DataLossError(absl::StrFormat(
            "resume: island %d's polish state: %s", k,
            polish.ok() ? "not its own or a second one" : polish.status().message()));
      }
      state.polish = *std::move(polish);
    }
    island.genomes.resize(static_cast<size_t>(sizes[k]) * n_genes);
    island.scores.resize(sizes[k]);
    island.ids.resize(sizes[k]);
    island.diagnostics.resize(sizes[k]);
  }
  std::vector<std::vector<bool>> seen(K);
  for (int k = 0; k < K; ++k) seen[k].resize(sizes[k]);
  for (const v1::Individual& ind : individuals) {
    const int k = static_cast<int>(ind.island());
    if (ind.slot() >= static_cast<uint32_t>(sizes[k]) || seen[k][ind.slot()] ||
        ind.genome_size() != n_genes) {
      return absl::DataLossError(
          absl::StrFormat("resume: individual %d does not fit island %d slot %d", ind.id(),
                          ind.island(), ind.slot()));
    }
    seen[k][ind.slot()] = true;
    ga::IslandState& island = state.islands[k];
    std::copy(ind.genome().begin(), ind.genome().end(),
              island.genomes.begin() + static_cast<size_t>(ind.slot()) * n_genes);
    island.scores[ind.slot()] = ind.fitness();
    island.ids[ind.slot()] = ind.id();
    island.diagnostics[ind.slot()].assign(ind.diagnostics().begin(), ind.diagnostics().end());
  }
  for (const v1::MigrationRecord& m : records.back().migrations()) {
    state.migrations.push_back({static_cast<int>(m.generation()), static_cast<int>(m.from_island()),
                                static_cast<int>(m.to_island()), m.individual_id(),
                                m.replaced_id()});
  }
  // The migrants in flight: sent after generation - lag + 1 (ToRows stored them where sent).
  const int first = std::max(0, state.generation - options.migration.lag + 2);
  for (int k = 0; k < K; ++k) {
    for (int g = first; g <= state.generation; ++g) {
      const v1::IslandStats& stats = records[g].islands(k);
      if (stats.outbox().empty()) continue;
      absl::StatusOr<ga::Outbox> outbox = ga::UnpackOutbox(stats.outbox(), k, g, n_genes);
      if (!outbox.ok()) {
        return absl::DataLossError(absl::StrCat("resume: ", outbox.status().message()));
      }
      state.outboxes.push_back(*std::move(outbox));
    }
  }
  return state;
}

}  // namespace pumatune::server

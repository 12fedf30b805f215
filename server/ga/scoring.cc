#include "server/ga/scoring.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "server/ga/population/rows.h"

namespace pumatune::ga {
namespace {

// The candidates' genomes that the cache does not hold, each once (cache hits are scored at
// once), and their results.
struct Batch {
  std::vector<double> genomes;      // search space, row-major
  std::vector<int> of;              // per candidate: its row in the batch, or -1 (a cache hit)
  std::vector<Evaluation> results;  // per row
};

Batch Gather(int n, const FitnessCache& cache, const std::vector<Candidate>& candidates,
             std::vector<IslandState>& islands, GenerationEvent& event) {
  Batch batch;
  batch.of.assign(candidates.size(), -1);
  absl::flat_hash_map<std::string, int> pending;
  for (size_t c = 0; c < candidates.size(); ++c) {
    IslandState& island = islands[candidates[c].island];
    const int slot = candidates[c].slot;
    const absl::Span<const double> row = Row(island, slot, n);
    if (const Evaluation* hit = cache.Find(row)) {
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

// The batch's results written to the islands; INTERNAL for a fitness that is not finite.
absl::Status Apply(const Batch& batch, const std::vector<Candidate>& candidates,
                   std::vector<IslandState>& islands, int generation) {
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
absl::Status VerifyTrusted(VerifyPolicy verify, BatchEvaluator& evaluator, Batch& batch,
                           const std::vector<Candidate>& candidates,
                           std::vector<IslandState>& islands, int generation,
                           const TrustedFn& trusted) {
  const int n_batch = static_cast<int>(batch.results.size());
  std::vector<bool> confirmed(n_batch, false);
  while (verify != VerifyPolicy::kNone && n_batch > 0) {
    std::vector<int> must;
    if (verify == VerifyPolicy::kAll) {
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
    if (absl::Status s = evaluator.Verify(which, absl::MakeSpan(batch.results)); !s.ok()) {
      return absl::Status(s.code(),
                          absl::StrFormat("generation %d: verifying: %s", generation, s.message()));
    }
    if (absl::Status s = Apply(batch, candidates, islands, generation); !s.ok()) return s;
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status Score(const Problem& problem, VerifyPolicy verify, BatchEvaluator& evaluator,
                   FitnessCache& cache, const std::vector<Candidate>& candidates,
                   std::vector<IslandState>& islands, GenerationEvent& event,
                   const TrustedFn& trusted) {
  const int n = problem.n_genes();
  Batch batch = Gather(n, cache, candidates, islands, event);
  const int n_batch = static_cast<int>(batch.results.size());
  if (n_batch > 0) {
    std::vector<double> values(batch.genomes.size());
    problem.DecodeRows(batch.genomes, absl::MakeSpan(values));
    const absl::Time start = absl::Now();
    absl::Status status = evaluator.Evaluate(values, n, absl::MakeSpan(batch.results));
    event.evaluation_time += absl::Now() - start;
    if (!status.ok()) {
      return absl::Status(status.code(),
                          absl::StrFormat("generation %d: %s", event.generation, status.message()));
    }
  }
  if (absl::Status s = Apply(batch, candidates, islands, event.generation); !s.ok()) return s;
  if (absl::Status s =
          VerifyTrusted(verify, evaluator, batch, candidates, islands, event.generation, trusted);
      !s.ok()) {
    return s;
  }
  for (int b = 0; b < n_batch; ++b) {
    cache.Insert(absl::MakeConstSpan(batch.genomes).subspan(static_cast<size_t>(b) * n, n),
                 std::move(batch.results[b]));
  }
  event.evaluations += n_batch;
  return absl::OkStatus();
}

}  // namespace pumatune::ga

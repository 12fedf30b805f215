// The GA engine's state as the store keeps it, and back: one GenerationRecord and the
// Individuals per generation (SPEC 7 Storage), from which a restarted coordinator resumes.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "pumatune/v1/ga.pb.h"
#include "server/ga/events.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"

namespace pumatune::server {

struct GenerationRows {
  v1::GenerationRecord record;
  std::vector<v1::Individual> individuals;  // by island, then slot
};

// The rows of the generation the engine has just produced (its observer's arguments).
GenerationRows ToRows(int64_t job_id, const ga::GenerationEvent& event, const ga::State& state,
                      int n_genes);

// The engine state after the last of `records` (generations 0..g, in order) with that
// generation's `individuals`: what Engine::Resume continues from, bit for bit.
absl::StatusOr<ga::State> FromRows(const ga::Options& options, int n_genes,
                                   absl::Span<const v1::GenerationRecord> records,
                                   absl::Span<const v1::Individual> individuals);

}  // namespace pumatune::server

#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "server/ga/migration_record.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"

namespace pumatune::ga {

// SPEC 5 Islands: when generation >= 1 and generation % interval == 0 (MATLAB migrates after
// producing a generation, never the initial one), the best m = round(fraction * min(N_k,
// N_k+1)) of island k (as MATLAB's ga, the smaller of the two sizes: a CMA-ES island's differs)
// are copied over the worst m of island k + 1 (forward) or of k - 1 and k + 1 (both, the
// worst m from k - 1 first, the next-worst m from k + 1), all choices on the state before
// migration. Migrants keep genome, score, id and diagnostics. Nothing happens with one island;
// with two islands and `both` the single neighbour receives once. Best and worst are by score,
// ties by slot; with `ranked` (NSGA-II islands, whose survivors are stored front by front) by
// slot alone, slot 0 best.
//
// Island by island, as the dataflow engine (engine.h) migrates: a sender's Outbox, then each
// receiver's MigrateInto with the outboxes of its MigrationSources. With a lag L
// (MigrationOptions::lag), a receiver takes at the end of its generation h the outboxes its
// sources filled at the end of their generation h - L + 1.

// Whether the islands send migrants at the end of `generation`.
bool SendsAt(const MigrationOptions& options, int islands, int generation);

// The islands that island `to` takes migrants from, in the order it takes them.
std::vector<int> MigrationSources(const MigrationOptions& options, int to, int islands);

// What island `island` sends at the end of `generation`: its best round(fraction * size) of
// `scored` (its state before migration), best first.
Outbox FillOutbox(const MigrationOptions& options, int n_genes, int island, int generation,
                  const IslandState& scored, bool ranked);

// Copies the migrants of `sources` (the outboxes of MigrationSources(options, to, ...), in that
// order) over the worst of `island`, island `to`'s state before migration at the end of
// `generation`. Returns the records, in the order they were made.
std::vector<Migration> MigrateInto(const MigrationOptions& options, int generation, int n_genes,
                                   int to, absl::Span<const Outbox* const> sources,
                                   IslandState& island, bool ranked);

// Bit-exact, all doubles: the sender's size N, the count m, then per migrant its id (the
// uint64's bits), fitness, diagnostics count, diagnostics and n_genes genes.
std::vector<double> PackOutbox(const Outbox& outbox, int n_genes);
// What PackOutbox wrote, as island `island`'s of `generation`; DATA_LOSS for what it cannot be.
absl::StatusOr<Outbox> UnpackOutbox(absl::Span<const double> packed, int island, int generation,
                                    int n_genes);

// All islands at once (lag 1), the records ordered by receiving island: as the outboxes of all
// islands then MigrateInto for each island in turn.
std::vector<Migration> Migrate(const MigrationOptions& options, int generation, int n_genes,
                               std::vector<IslandState>& islands, bool ranked = false);

}  // namespace pumatune::ga

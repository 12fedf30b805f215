#pragma once

#include <vector>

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
// slot alone, slot 0 best. Returns the records.
std::vector<Migration> Migrate(const MigrationOptions& options, int generation, int n_genes,
                               std::vector<IslandState>& islands, bool ranked = false);

}  // namespace pumatune::ga

#include "server/ga/trusted_slots.h"

#include <algorithm>
#include <cmath>

#include "absl/container/flat_hash_set.h"
#include "server/ga/nsga2_island.h"
#include "server/ga/operators/ranking.h"

namespace pumatune::ga {

std::vector<int> TrustedSlots(const Options& options, int island, int generation,
                              const IslandState& state) {
  const Algorithm algorithm = options.algorithm(island);
  if (algorithm == Algorithm::kNsga2) {
    IslandState told = state;
    TellNsga2Island(options, told);
    const absl::flat_hash_set<uint64_t> survivors(told.ids.begin(), told.ids.end());
    std::vector<int> slots;
    for (int i = 0; i < state.size(); ++i) {
      if (survivors.contains(state.ids[i])) slots.push_back(i);
    }
    return slots;
  }
  int count = algorithm == Algorithm::kGa ? std::max(options.elite_count, 1) : 1;
  const MigrationOptions& migration = options.migration;
  if (options.islands > 1 && generation >= 1 && generation % migration.interval == 0) {
    count = std::max(count, static_cast<int>(std::round(migration.fraction * state.size())));
  }
  std::vector<int> slots = SortByScore(state.scores);
  slots.resize(std::min<size_t>(slots.size(), count));
  return slots;
}

}  // namespace pumatune::ga

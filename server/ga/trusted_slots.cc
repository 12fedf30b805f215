#include "server/ga/trusted_slots.h"

#include <algorithm>
#include <cmath>

#include "server/ga/operators/ranking.h"

namespace pumatune::ga {

std::vector<int> BestTrusted(const Options& options, int generation, const IslandState& state,
                             int count) {
  const MigrationOptions& migration = options.migration;
  if (options.islands > 1 && generation >= 1 && generation % migration.interval == 0) {
    count = std::max(count, static_cast<int>(std::round(migration.fraction * state.size())));
  }
  std::vector<int> slots = SortByScore(state.scores);
  slots.resize(std::min<size_t>(slots.size(), count));
  return slots;
}

}  // namespace pumatune::ga

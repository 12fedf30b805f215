#include "server/ga/migration.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "server/ga/operators/ranking.h"

namespace pumatune::ga {

std::vector<Migration> Migrate(const MigrationOptions& options, int generation, int n_genes,
                               std::vector<IslandState>& islands, bool ranked) {
  const int k_islands = static_cast<int>(islands.size());
  std::vector<Migration> records;
  if (k_islands < 2 || generation < 1 || generation % options.interval != 0) return records;
  const std::vector<IslandState> before = islands;
  std::vector<std::vector<int>> order(k_islands);
  for (int k = 0; k < k_islands; ++k) {
    if (ranked) {
      order[k].resize(before[k].size());
      std::iota(order[k].begin(), order[k].end(), 0);
    } else {
      order[k] = SortByScore(before[k].scores);
    }
  }

  for (int to = 0; to < k_islands; ++to) {
    std::vector<int> sources = {(to - 1 + k_islands) % k_islands};
    const int right = (to + 1) % k_islands;
    if (options.direction == MigrationDirection::kBoth && right != sources[0]) {
      sources.push_back(right);
    }
    const int n_to = before[to].size();
    int worst_used = 0;
    for (int from : sources) {
      const int m = std::min(
          static_cast<int>(std::round(options.fraction * std::min(before[from].size(), n_to))),
          n_to - worst_used);
      for (int i = 0; i < m; ++i, ++worst_used) {
        const int src = order[from][i];
        const int dst = order[to][n_to - 1 - worst_used];
        const IslandState& s = before[from];
        IslandState& d = islands[to];
        records.push_back({generation, from, to, s.ids[src], before[to].ids[dst]});
        std::copy_n(s.genomes.begin() + static_cast<size_t>(src) * n_genes, n_genes,
                    d.genomes.begin() + static_cast<size_t>(dst) * n_genes);
        d.scores[dst] = s.scores[src];
        d.ids[dst] = s.ids[src];
        d.diagnostics[dst] = s.diagnostics[src];
      }
    }
  }
  return records;
}

}  // namespace pumatune::ga

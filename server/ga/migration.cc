#include "server/ga/migration.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "server/ga/operators/ranking.h"
#include "server/ga/population/rows.h"

namespace pumatune::ga {
namespace {

// Slots best first: by score, ties by slot, or by slot alone when ranked.
std::vector<int> BestFirst(const IslandState& island, bool ranked) {
  if (!ranked) return SortByScore(island.scores);
  std::vector<int> order(island.size());
  std::iota(order.begin(), order.end(), 0);
  return order;
}

int Migrants(const MigrationOptions& options, int n_from, int n_to) {
  return static_cast<int>(std::round(options.fraction * std::min(n_from, n_to)));
}

}  // namespace

bool SendsAt(const MigrationOptions& options, int islands, int generation) {
  return islands >= 2 && generation >= 1 && generation % options.interval == 0;
}

std::vector<int> MigrationSources(const MigrationOptions& options, int to, int islands) {
  std::vector<int> sources = {(to - 1 + islands) % islands};
  const int right = (to + 1) % islands;
  if (options.direction == MigrationDirection::kBoth && right != sources[0]) {
    sources.push_back(right);
  }
  return sources;
}

Outbox FillOutbox(const MigrationOptions& options, int n_genes, int island, int generation,
                  const IslandState& scored, bool ranked) {
  const std::vector<int> order = BestFirst(scored, ranked);
  const int m = std::min(Migrants(options, scored.size(), scored.size()), scored.size());
  Outbox out{island, generation, scored.size(), EmptyIsland(m, n_genes)};
  for (int i = 0; i < m; ++i) CopyIndividual(scored, order[i], out.best, i, n_genes);
  return out;
}

std::vector<Migration> MigrateInto(const MigrationOptions& options, int generation, int n_genes,
                                   int to, absl::Span<const Outbox* const> sources,
                                   IslandState& island, bool ranked) {
  std::vector<Migration> records;
  const std::vector<int> order = BestFirst(island, ranked);
  const std::vector<uint64_t> replaced = island.ids;
  const int n_to = island.size();
  int worst_used = 0;
  for (const Outbox* from : sources) {
    const int m = std::min(Migrants(options, from->size, n_to), n_to - worst_used);
    for (int i = 0; i < m; ++i, ++worst_used) {
      const int dst = order[n_to - 1 - worst_used];
      records.push_back({generation, from->island, to, from->best.ids[i], replaced[dst]});
      CopyIndividual(from->best, i, island, dst, n_genes);
    }
  }
  return records;
}

std::vector<Migration> Migrate(const MigrationOptions& options, int generation, int n_genes,
                               std::vector<IslandState>& islands, bool ranked) {
  const int k_islands = static_cast<int>(islands.size());
  std::vector<Migration> records;
  if (!SendsAt(options, k_islands, generation)) return records;
  std::vector<Outbox> outboxes;
  for (int k = 0; k < k_islands; ++k) {
    outboxes.push_back(FillOutbox(options, n_genes, k, generation, islands[k], ranked));
  }
  for (int to = 0; to < k_islands; ++to) {
    std::vector<const Outbox*> sources;
    for (int from : MigrationSources(options, to, k_islands)) sources.push_back(&outboxes[from]);
    for (const Migration& m :
         MigrateInto(options, generation, n_genes, to, sources, islands[to], ranked)) {
      records.push_back(m);
    }
  }
  return records;
}

}  // namespace pumatune::ga

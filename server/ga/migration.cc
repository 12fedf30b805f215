#include "server/ga/migration.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>

#include "absl/strings/str_format.h"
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

std::vector<double> PackOutbox(const Outbox& outbox, int n_genes) {
  const IslandState& best = outbox.best;
  std::vector<double> packed = {static_cast<double>(outbox.size), static_cast<double>(best.size())};
  for (int i = 0; i < best.size(); ++i) {
    packed.push_back(std::bit_cast<double>(best.ids[i]));
    packed.push_back(best.scores[i]);
    packed.push_back(static_cast<double>(best.diagnostics[i].size()));
    packed.insert(packed.end(), best.diagnostics[i].begin(), best.diagnostics[i].end());
    const absl::Span<const double> genome = Row(best, i, n_genes);
    packed.insert(packed.end(), genome.begin(), genome.end());
  }
  return packed;
}

absl::StatusOr<Outbox> UnpackOutbox(absl::Span<const double> packed, int island, int generation,
                                    int n_genes) {
  const auto bad = [&](absl::string_view what) {
    return absl::DataLossError(
        absl::StrFormat("island %d's outbox of generation %d: %s", island, generation, what));
  };
  const auto whole = [](double v, double max) { return v >= 0 && v <= max && v == std::floor(v); };
  if (packed.size() < 2 || !whole(packed[0], 1 << 30) || !whole(packed[1], packed[0])) {
    return bad("no size and count");
  }
  const int m = static_cast<int>(packed[1]);
  Outbox out{island, generation, static_cast<int>(packed[0]), EmptyIsland(m, n_genes)};
  size_t at = 2;
  for (int i = 0; i < m; ++i) {
    if (packed.size() < at + 3 || !whole(packed[at + 2], 1 << 30)) return bad("cut short");
    const size_t d = static_cast<size_t>(packed[at + 2]);
    if (packed.size() < at + 3 + d + n_genes) return bad("cut short");
    out.best.ids[i] = std::bit_cast<uint64_t>(packed[at]);
    out.best.scores[i] = packed[at + 1];
    out.best.diagnostics[i].assign(packed.begin() + at + 3, packed.begin() + at + 3 + d);
    std::copy_n(packed.begin() + at + 3 + d, n_genes, Row(out.best, i, n_genes).begin());
    at += 3 + d + n_genes;
  }
  if (at != packed.size()) return bad("longer than its migrants");
  return out;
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

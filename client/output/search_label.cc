#include "client/output/search_label.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/types/span.h"
#include "client/output/text_table.h"
#include "server/ga/cmaes/cmaes.h"
#include "server/ga/hybrid_polish.h"

namespace pumatune::cli {
namespace {

// The gene count a packed state was written for: cmaes::Pack stores it at [1], PackPolish after
// its layout tag (hybrid_polish.h).
int CmaesGenes(absl::Span<const double> packed) {
  return packed.size() > 1 && packed[1] >= 1 && packed[1] < 1e6 ? static_cast<int>(packed[1]) : 0;
}

absl::StatusOr<ga::PolishState> UnpackPolish(const v1::IslandStats& island) {
  const int n = ga::PackedPolishGenes(island.polish_state());
  if (n < 1) return absl::DataLossError("too short");
  return ga::UnpackPolish(island.polish_state(), n);
}

}  // namespace

std::string SearchLabel(const v1::IslandStats& island) {
  if (!island.polish_state().empty()) {
    absl::StatusOr<ga::PolishState> polish = UnpackPolish(island);
    return polish.ok() ? absl::StrCat("polish mesh ", FormatNumber(polish->search.mesh))
                       : "polish ?";
  }
  if (!island.cmaes_state().empty()) {
    const int n = CmaesGenes(island.cmaes_state());
    absl::StatusOr<ga::cmaes::State> s =
        n >= 1 ? ga::cmaes::Unpack(island.cmaes_state(), n)
               : absl::StatusOr<ga::cmaes::State>(absl::DataLossError("no gene count"));
    if (!s.ok()) return "cmaes ?";
    std::string label = absl::StrCat("cmaes lambda ", s->lambda, " sigma ", FormatNumber(s->sigma));
    if (s->restarts > 0) absl::StrAppend(&label, ", restart ", s->restarts);
    return label;
  }
  return "ga";
}

std::optional<ga::PolishState> PolishOf(const v1::GenerationRecord& generation) {
  for (const v1::IslandStats& island : generation.islands()) {
    if (island.polish_state().empty()) continue;
    absl::StatusOr<ga::PolishState> polish = UnpackPolish(island);
    if (polish.ok()) return *std::move(polish);
    return std::nullopt;
  }
  return std::nullopt;
}

bool AnyBeyondGa(const v1::GetGenerationsResponse& history) {
  for (const v1::GenerationRecord& g : history.generations()) {
    for (const v1::IslandStats& i : g.islands()) {
      if (!i.cmaes_state().empty() || !i.polish_state().empty()) return true;
    }
  }
  return false;
}

}  // namespace pumatune::cli

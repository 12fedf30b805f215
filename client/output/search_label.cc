#include "client/output/search_label.h"

#include "absl/strings/str_cat.h"
#include "client/output/text_table.h"

namespace pumatune::cli {

std::string SearchLabel(const v1::IslandStats& island) {
  const v1::IslandSearch& s = island.search();
  switch (s.kind()) {
    case v1::IslandSearch::KIND_POLISH:
      return s.unreadable() ? "polish ?" : absl::StrCat("polish mesh ", FormatNumber(s.mesh()));
    case v1::IslandSearch::KIND_CMAES: {
      if (s.unreadable()) return "cmaes ?";
      std::string label =
          absl::StrCat("cmaes lambda ", s.lambda(), " sigma ", FormatNumber(s.sigma()));
      if (s.restarts() > 0) absl::StrAppend(&label, ", restart ", s.restarts());
      return label;
    }
    default:
      return "ga";
  }
}

std::optional<v1::IslandSearch> PolishOf(const v1::GenerationRecord& generation) {
  for (const v1::IslandStats& island : generation.islands()) {
    if (island.search().kind() != v1::IslandSearch::KIND_POLISH) continue;
    if (island.search().unreadable()) return std::nullopt;
    return island.search();
  }
  return std::nullopt;
}

bool AnyBeyondGa(const v1::GetGenerationsResponse& history) {
  for (const v1::GenerationRecord& g : history.generations()) {
    for (const v1::IslandStats& i : g.islands()) {
      if (i.search().kind() == v1::IslandSearch::KIND_CMAES ||
          i.search().kind() == v1::IslandSearch::KIND_POLISH) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace pumatune::cli

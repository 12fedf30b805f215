#include "client/output/search_label.h"

#include "absl/strings/str_cat.h"
#include "client/output/text_table.h"

namespace pumatune::cli {

std::string SearchLabel(const v1::IslandStats& island) {
  const v1::IslandSearch& s = island.search();
  switch (s.kind_case()) {
    case v1::IslandSearch::kPolish:
      return s.unreadable() ? "polish ?"
                            : absl::StrCat("polish mesh ", FormatNumber(s.polish().mesh()));
    case v1::IslandSearch::kCmaes: {
      if (s.unreadable()) return "cmaes ?";
      std::string label = absl::StrCat("cmaes lambda ", s.cmaes().lambda(), " sigma ",
                                       FormatNumber(s.cmaes().sigma()));
      if (s.cmaes().restarts() > 0) absl::StrAppend(&label, ", restart ", s.cmaes().restarts());
      return label;
    }
    case v1::IslandSearch::KIND_NOT_SET:
      break;
  }
  return s.unreadable() ? "?" : "ga";
}

std::optional<v1::IslandSearch::Polish> PolishOf(const v1::GenerationRecord& generation) {
  for (const v1::IslandStats& island : generation.islands()) {
    if (!island.search().has_polish()) continue;
    if (island.search().unreadable()) return std::nullopt;
    return island.search().polish();
  }
  return std::nullopt;
}

bool AnyBeyondGa(const v1::GetGenerationsResponse& history) {
  for (const v1::GenerationRecord& g : history.generations()) {
    for (const v1::IslandStats& i : g.islands()) {
      if (i.search().kind_case() != v1::IslandSearch::KIND_NOT_SET || i.search().unreadable()) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace pumatune::cli

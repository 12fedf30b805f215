#include "server/ga/hybrid_polish.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_format.h"
#include "server/ga/packed_values.h"
#include "server/ga/population/rows.h"
#include "server/ga/unit_box.h"

namespace pumatune::ga {
namespace {

constexpr int kHeader = 3;  // reason, island, budget
// PackPolish's [3]: a value beyond the center's [0, 1], where the layout before the gene count
// held the center's first coordinate; [4] is then n.
constexpr double kLayoutTag = 2.0;
constexpr int kTaggedHeader = kHeader + 2;

bool IsTagged(absl::Span<const double> packed) {
  return packed.size() > kTaggedHeader && packed[kHeader] == kLayoutTag;
}

}  // namespace

bool PolishFollows(const PolishOptions& options, StopReason reason) {
  return options.budget_fraction > 0.0 &&
         (reason == StopReason::kGenerations || reason == StopReason::kStallGenerations ||
          reason == StopReason::kMaxEvaluations);
}

absl::Status ValidatePolish(const PolishOptions& o) {
  if (!(o.budget_fraction >= 0.0 && o.budget_fraction <= 1.0)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "polish.budget_fraction must be in [0, 1] (of the evaluations the islands spent), got %g",
        o.budget_fraction));
  }
  if (o.budget_fraction == 0.0) return absl::OkStatus();
  return polish::Validate(PatternOptions(o, 1));
}

polish::PatternSearchOptions PatternOptions(const PolishOptions& options, int64_t budget) {
  polish::PatternSearchOptions o;
  o.initial_mesh = options.initial_mesh;
  o.mesh_tolerance = options.mesh_tolerance;
  o.max_evaluations = budget;
  o.combined_search = options.combined_search;
  return o;
}

PolishState StartPolish(const Problem& problem, const PolishOptions& options, const State& state,
                        StopReason reason) {
  PolishState p;
  p.reason = reason;
  int slot = 0;
  double best = state.islands[0].scores[0];
  for (size_t k = 0; k < state.islands.size(); ++k) {
    const std::vector<double>& scores = state.islands[k].scores;
    for (size_t i = 0; i < scores.size(); ++i) {
      if (scores[i] < best) {
        best = scores[i];
        p.island = static_cast<int>(k);
        slot = static_cast<int>(i);
      }
    }
  }
  p.budget = std::max<int64_t>(
      1, std::llround(options.budget_fraction * static_cast<double>(state.evaluations)));
  const int n = problem.n_genes();
  std::vector<double> center(n);
  ToUnit(problem, Row(state.islands[p.island], slot, n), absl::MakeSpan(center));
  p.search = polish::StartPatternSearch(PatternOptions(options, p.budget), center, best);
  return p;
}

std::vector<double> PackPolish(const PolishState& state) {
  std::vector<double> packed = {static_cast<double>(state.reason),
                                static_cast<double>(state.island),
                                static_cast<double>(state.budget), kLayoutTag,
                                static_cast<double>(state.search.center.size())};
  const std::vector<double> search = polish::Pack(state.search);
  packed.insert(packed.end(), search.begin(), search.end());
  return packed;
}

absl::StatusOr<PolishState> UnpackPolish(absl::Span<const double> packed, int n) {
  if (packed.size() < kHeader) {
    return absl::DataLossError(absl::StrFormat("polish state must hold at least %d values, got %d",
                                               kHeader, packed.size()));
  }
  if (!IsWholeIn(packed[0], 0, static_cast<double>(StopReason::kMaxEvaluations)) ||
      !IsWholeIn(packed[1], 0, 65535) || !IsWholeIn(packed[2], 1, kMaxExactInteger)) {
    return absl::DataLossError(absl::StrFormat("polish state has reason %g, island %g, budget %g",
                                               packed[0], packed[1], packed[2]));
  }
  if (IsTagged(packed) && packed[kHeader + 1] != n) {
    return absl::DataLossError(
        absl::StrFormat("polish state is for %g genes, not %d", packed[kHeader + 1], n));
  }
  absl::StatusOr<polish::PatternSearchState> search =
      polish::Unpack(packed.subspan(IsTagged(packed) ? kTaggedHeader : kHeader), n);
  if (!search.ok()) return absl::DataLossError(search.status().message());
  PolishState state;
  state.reason = static_cast<StopReason>(static_cast<int>(packed[0]));
  state.island = static_cast<int>(packed[1]);
  state.budget = static_cast<int64_t>(packed[2]);
  state.search = *std::move(search);
  return state;
}

}  // namespace pumatune::ga

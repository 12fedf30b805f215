#include "server/ga/polish/pattern_search.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"
#include "server/ga/packed_values.h"

namespace pumatune::ga::polish {
namespace {

// D_0 when options.initial_mesh is 0.
constexpr double kDefaultInitialMesh = 0.1;
// Below it c +- D could round to c for some c in [0, 1] (Validate).
constexpr double kMinMeshTolerance = std::numeric_limits<double>::epsilon();
// Pack's fields between the center and s_k.
constexpr int kPackedScalars = 6;

double InitialMesh(const PatternSearchOptions& options) {
  return options.initial_mesh == 0.0 ? kDefaultInitialMesh : options.initial_mesh;
}

absl::Status Invalid(const char* field, const char* requirement, double value) {
  return absl::InvalidArgumentError(
      absl::StrFormat("polish.%s must be %s, got %g", field, requirement, value));
}

// The reason to stop after a poll, or kRunning.
PatternSearchStop StopAfterPoll(const PatternSearchOptions& options,
                                const PatternSearchState& state) {
  if (state.mesh < options.mesh_tolerance) return PatternSearchStop::kMeshTolerance;
  if (state.evaluations >= options.max_evaluations) return PatternSearchStop::kMaxEvaluations;
  return PatternSearchStop::kRunning;
}

// An axis point of a poll: c_k with coordinate j moved to `moved`.
struct AxisMove {
  int j;
  double moved;
};

// The poll's axis points P(c + D d) over d = +e_1, ..., +e_n, -e_1, ..., -e_n, without those
// equal to c.
std::vector<AxisMove> AxisMoves(absl::Span<const double> center, double mesh) {
  const int n = static_cast<int>(center.size());
  std::vector<AxisMove> moves;
  for (int d = 0; d < 2 * n; ++d) {
    const int j = d % n;
    const double c = center[j];
    const double moved = d < n ? std::min(c + mesh, 1.0) : std::max(c - mesh, 0.0);
    if (moved != c) moves.push_back({j, moved});
  }
  return moves;
}

// s_{k+1} (pattern_search.h) from poll k, which evaluated `f` at the points of Poll(options,
// state); `next` is the state after it. Empty when it equals c_{k+1} or a point of poll k + 1.
std::vector<double> NextSearch(const PatternSearchState& state, const PatternSearchState& next,
                               absl::Span<const double> f) {
  const size_t n = state.center.size();
  const int first_axis = state.search.empty() ? 0 : 1;
  const std::vector<AxisMove> moves = AxisMoves(state.center, state.mesh);
  // delta_j: the move of axis j's best strictly improving point, 0 if none.
  std::vector<double> delta(n, 0.0);
  std::vector<double> f_axis(n, state.f_center);
  for (size_t i = first_axis; i < f.size(); ++i) {
    const AxisMove& m = moves[i - first_axis];
    if (f[i] < f_axis[m.j]) {
      f_axis[m.j] = f[i];
      delta[m.j] = m.moved - state.center[m.j];
    }
  }
  if (next.accepted >= first_axis) delta[moves[next.accepted - first_axis].j] = 0.0;
  std::vector<double> s = next.center;
  int changed = 0;
  int last = -1;
  for (size_t j = 0; j < n; ++j) {
    if (delta[j] == 0.0) continue;
    s[j] = std::clamp(s[j] + delta[j], 0.0, 1.0);
    if (s[j] != next.center[j]) {
      ++changed;
      last = static_cast<int>(j);
    }
  }
  if (changed == 0) return {};
  if (changed == 1) {
    const double c = next.center[last];
    if (s[last] == std::min(c + next.mesh, 1.0) || s[last] == std::max(c - next.mesh, 0.0)) {
      return {};
    }
  }
  return s;
}

absl::Status InvalidPacked(const char* what, double value) {
  return absl::InvalidArgumentError(
      absl::StrFormat("packed pattern search state: %s, got %g", what, value));
}

}  // namespace

absl::Status Validate(const PatternSearchOptions& o) {
  if (!(o.initial_mesh == 0.0 || (o.initial_mesh > 0.0 && o.initial_mesh <= 1.0))) {
    return Invalid("initial_mesh", "0 (for 0.1) or in (0, 1]", o.initial_mesh);
  }
  if (!(std::isfinite(o.expansion) && o.expansion >= 1.0)) {
    return Invalid("expansion", ">= 1", o.expansion);
  }
  if (!(o.contraction > 0.0 && o.contraction < 1.0)) {
    return Invalid("contraction", "in (0, 1)", o.contraction);
  }
  const double mesh = InitialMesh(o);
  if (!(o.mesh_tolerance >= kMinMeshTolerance && o.mesh_tolerance <= mesh)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("polish.mesh_tolerance must be in [2^-52, initial mesh %g], got %g", mesh,
                        o.mesh_tolerance));
  }
  if (o.max_evaluations < 1 || static_cast<double>(o.max_evaluations) > kMaxExactInteger) {
    return absl::InvalidArgumentError(
        absl::StrFormat("polish.max_evaluations must be in [1, 2^53], got %d", o.max_evaluations));
  }
  return absl::OkStatus();
}

PatternSearchState StartPatternSearch(const PatternSearchOptions& options,
                                      absl::Span<const double> center, double f_center) {
  assert(!center.empty());
  PatternSearchState state;
  state.center.assign(center.begin(), center.end());
  state.f_center = f_center;
  state.mesh = InitialMesh(options);
  return state;
}

std::vector<double> Poll(const PatternSearchOptions& options, const PatternSearchState& state) {
  std::vector<double> points;
  if (state.done) return points;
  const int n = static_cast<int>(state.center.size());
  const int64_t remaining = options.max_evaluations - state.evaluations;
  int64_t k = 0;
  if (!state.search.empty()) {
    points = state.search;
    ++k;
  }
  for (const AxisMove& m : AxisMoves(state.center, state.mesh)) {
    if (k >= remaining) break;
    points.insert(points.end(), state.center.begin(), state.center.end());
    points[k * n + m.j] = m.moved;
    ++k;
  }
  return points;
}

PatternSearchState Advance(const PatternSearchOptions& options, const PatternSearchState& state,
                           absl::Span<const double> points, absl::Span<const double> f) {
  const size_t n = state.center.size();
  assert(!state.done && !f.empty() && points.size() == f.size() * n);
  assert(std::ranges::equal(points, Poll(options, state)));
  int best = 0;
  for (size_t i = 1; i < f.size(); ++i) {
    if (f[i] < f[best]) best = static_cast<int>(i);
  }
  PatternSearchState next = state;
  ++next.iteration;
  next.evaluations += static_cast<int64_t>(f.size());
  if (f[best] < state.f_center) {
    const auto row = points.subspan(best * n, n);
    next.center.assign(row.begin(), row.end());
    next.f_center = f[best];
    next.mesh = std::min(options.expansion * state.mesh, 1.0);
    next.accepted = best;
  } else {
    next.mesh = options.contraction * state.mesh;
    next.accepted = -1;
  }
  next.reason = StopAfterPoll(options, next);
  next.done = next.reason != PatternSearchStop::kRunning;
  next.search.clear();
  if (options.combined_search && !next.done) next.search = NextSearch(state, next, f);
  return next;
}

std::vector<double> Pack(const PatternSearchState& state) {
  std::vector<double> packed = state.center;
  packed.insert(packed.end(),
                {state.f_center, state.mesh, static_cast<double>(state.iteration),
                 static_cast<double>(state.evaluations), static_cast<double>(state.accepted),
                 static_cast<double>(state.reason)});
  const std::vector<double>& search = state.search.empty() ? state.center : state.search;
  packed.insert(packed.end(), search.begin(), search.end());
  return packed;
}

absl::StatusOr<PatternSearchState> Unpack(absl::Span<const double> packed, int n) {
  if (n < 1) return InvalidPacked("n must be >= 1", n);
  const size_t legacy = static_cast<size_t>(n) + kPackedScalars;
  if (packed.size() != legacy && packed.size() != legacy + n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "packed pattern search state: must hold 2n + 6 = %d values (or n + 6 = %d), got %d",
        legacy + n, legacy, packed.size()));
  }
  PatternSearchState state;
  state.center.assign(packed.begin(), packed.begin() + n);
  for (double u : state.center) {
    if (!(u >= 0.0 && u <= 1.0)) return InvalidPacked("center must lie in [0, 1]", u);
  }
  const double* s = packed.data() + n;
  if (!std::isfinite(s[0])) return InvalidPacked("f_center must be finite", s[0]);
  if (!IsWholeIn(s[5], 0.0, 2.0)) return InvalidPacked("reason must be 0, 1 or 2", s[5]);
  state.f_center = s[0];
  state.reason = static_cast<PatternSearchStop>(static_cast<int>(s[5]));
  state.done = state.reason != PatternSearchStop::kRunning;
  // A finished search may have contracted D below any positive bound; a running one polls it.
  if (!(s[1] <= 1.0 && (state.done ? s[1] >= 0.0 : s[1] > 0.0))) {
    return InvalidPacked("mesh must be in (0, 1] while running, [0, 1] once done", s[1]);
  }
  state.mesh = s[1];
  if (!IsWholeIn(s[2], 0.0, std::numeric_limits<int>::max())) {
    return InvalidPacked("iteration must be an integer in [0, 2^31)", s[2]);
  }
  if (!IsWholeIn(s[3], 0.0, kMaxExactInteger)) {
    return InvalidPacked("evaluations must be an integer in [0, 2^53]", s[3]);
  }
  if (!IsWholeIn(s[4], -1.0, 2.0 * n)) {
    return InvalidPacked("accepted must be an integer in [-1, 2n]", s[4]);
  }
  state.iteration = static_cast<int>(s[2]);
  state.evaluations = static_cast<int64_t>(s[3]);
  state.accepted = static_cast<int>(s[4]);
  if (packed.size() == legacy) return state;
  const auto search = packed.subspan(legacy);
  for (double u : search) {
    if (!(u >= 0.0 && u <= 1.0)) return InvalidPacked("s_k must lie in [0, 1]", u);
  }
  if (!std::ranges::equal(search, state.center)) state.search.assign(search.begin(), search.end());
  return state;
}

}  // namespace pumatune::ga::polish

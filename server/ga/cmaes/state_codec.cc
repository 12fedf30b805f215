#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"
#include "server/ga/cmaes/cmaes.h"
#include "server/ga/packed_values.h"

namespace pumatune::ga::cmaes {
namespace {

constexpr size_t kHeader = 8;

size_t PackedSize(int n, size_t history) {
  const size_t dn = static_cast<size_t>(n);
  return kHeader + 3 * dn + dn * dn + history;
}

absl::Status Corrupt(const char* what, double value) {
  return absl::DataLossError(absl::StrFormat("packed cmaes state: %s, got %g", what, value));
}

}  // namespace

std::vector<double> Pack(const State& s) {
  const int n = static_cast<int>(s.mean.size());
  std::vector<double> out;
  out.reserve(PackedSize(n, s.best_history.size()));
  out.insert(out.end(), {static_cast<double>(kStateLayoutVersion), static_cast<double>(n),
                         static_cast<double>(s.lambda), static_cast<double>(s.iteration),
                         static_cast<double>(s.restarts), s.sigma, s.worst_f,
                         static_cast<double>(s.best_history.size())});
  for (const Eigen::VectorXd* v : {&s.mean, &s.p_sigma, &s.p_c}) {
    out.insert(out.end(), v->data(), v->data() + n);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) out.push_back(s.C(i, j));
  }
  out.insert(out.end(), s.best_history.begin(), s.best_history.end());
  return out;
}

absl::StatusOr<State> Unpack(absl::Span<const double> packed, int n) {
  if (n < 1) return absl::InvalidArgumentError(absl::StrFormat("n must be >= 1, got %d", n));
  if (packed.size() < kHeader) {
    return Corrupt("fewer values than the 8 of the header", static_cast<double>(packed.size()));
  }
  constexpr double kMaxInt = std::numeric_limits<int>::max();
  if (packed[0] != kStateLayoutVersion) return Corrupt("layout version must be 1", packed[0]);
  if (packed[1] != n) {
    return absl::DataLossError(
        absl::StrFormat("packed cmaes state: n must be %d, got %g", n, packed[1]));
  }
  if (!IsWholeIn(packed[2], 2, kMaxInt))
    return Corrupt("lambda must be a whole number >= 2", packed[2]);
  if (!IsWholeIn(packed[3], 0, kMaxInt)) {
    return Corrupt("iteration must be a whole number >= 0", packed[3]);
  }
  if (!IsWholeIn(packed[4], 0, kMaxInt)) {
    return Corrupt("restarts must be a whole number >= 0", packed[4]);
  }
  if (!(std::isfinite(packed[5]) && packed[5] > 0.0)) {
    return Corrupt("sigma must be finite and > 0", packed[5]);
  }
  if (std::isnan(packed[6])) return Corrupt("worst_f must not be NaN", packed[6]);
  const double history = std::min(packed[3], static_cast<double>(kMaxHistory));
  if (packed[7] != history) {
    return absl::DataLossError(absl::StrFormat(
        "packed cmaes state: best_history must hold min(iteration, %d) = %g values, got %g",
        kMaxHistory, history, packed[7]));
  }
  const size_t h = static_cast<size_t>(history);
  if (packed.size() != PackedSize(n, h)) {
    return absl::DataLossError(
        absl::StrFormat("packed cmaes state: %d values for n = %d and %d best values, got %d",
                        PackedSize(n, h), n, h, packed.size()));
  }

  State s;
  s.lambda = static_cast<int>(packed[2]);
  s.iteration = static_cast<int>(packed[3]);
  s.restarts = static_cast<int>(packed[4]);
  s.sigma = packed[5];
  s.worst_f = packed[6];
  const double* p = packed.data() + kHeader;
  for (Eigen::VectorXd* v : {&s.mean, &s.p_sigma, &s.p_c}) {
    *v = Eigen::Map<const Eigen::VectorXd>(p, n);
    p += n;
  }
  s.C.resize(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) s.C(i, j) = *p++;
  }
  s.best_history.assign(p, p + h);
  if (!s.mean.allFinite() || !s.p_sigma.allFinite() || !s.p_c.allFinite() || !s.C.allFinite()) {
    return absl::DataLossError("packed cmaes state: mean, paths and C must be finite");
  }
  if (s.C != s.C.transpose()) {
    return absl::DataLossError("packed cmaes state: C must be exactly symmetric");
  }
  if (s.C.diagonal().minCoeff() <= 0.0) {
    return Corrupt("C's diagonal must be > 0", s.C.diagonal().minCoeff());
  }
  for (double v : s.best_history) {
    if (std::isnan(v)) return Corrupt("best_history must not hold NaN", v);
  }
  return s;
}

}  // namespace pumatune::ga::cmaes

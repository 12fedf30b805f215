#include "worker/sim/trajectory.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace pumatune::sim {

Desired SinusoidTrajectory::Evaluate(double t, double) const {
  constexpr double kTwoPi = 6.28318530717958647692;
  Desired d;
  for (int i = 0; i < robot::kDof; ++i) {
    const double w = kTwoPi * f_[i];
    const double s = std::sin(w * t), c = std::cos(w * t);
    d.theta[i] = q0_[i] + A_[i] * s;
    d.theta_d[i] = A_[i] * w * c;
    d.theta_dd[i] = -A_[i] * w * w * s;
  }
  return d;
}

absl::StatusOr<SplineTrajectory> SplineTrajectory::Create(std::vector<double> t,
                                                          std::vector<Vector6> theta) {
  const size_t n = t.size();
  if (n < 2 || theta.size() != n) {
    return absl::InvalidArgumentError(
        absl::StrFormat("trajectory: needs at least 2 samples with one time each, got %d times "
                        "and %d samples",
                        n, theta.size()));
  }
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(t[k]) || !theta[k].allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrFormat("trajectory: sample %d is not finite", k + 1));
    }
    if (k > 0 && !(t[k] > t[k - 1])) {
      return absl::InvalidArgumentError(
          absl::StrFormat("trajectory: times must increase strictly, sample %d has t = %g after %g",
                          k + 1, t[k], t[k - 1]));
    }
  }
  // Natural cubic spline: solve the tridiagonal system for the knot second derivatives m_k with
  // m_0 = m_{n-1} = 0 (Thomas algorithm), all joints at once.
  std::vector<Vector6> m(n, Vector6::Zero());
  std::vector<double> c_prime(n, 0.0);
  std::vector<Vector6> d_prime(n, Vector6::Zero());
  for (size_t k = 1; k + 1 < n; ++k) {
    const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
    const double a = h0 / 6, b = (h0 + h1) / 3, c = h1 / 6;
    const Vector6 rhs = (theta[k + 1] - theta[k]) / h1 - (theta[k] - theta[k - 1]) / h0;
    const double denom = b - a * c_prime[k - 1];
    c_prime[k] = c / denom;
    d_prime[k] = (rhs - a * d_prime[k - 1]) / denom;
  }
  for (size_t k = n - 2; k >= 1; --k) {
    m[k] = d_prime[k] - c_prime[k] * m[k + 1];
  }
  return SplineTrajectory(std::move(t), std::move(theta), std::move(m));
}

Desired SplineTrajectory::Evaluate(double t, double t_piece) const {
  Desired d;
  if (t_piece < t_.front()) {
    d.theta = theta_.front();
    return d;
  }
  if (t_piece >= t_.back()) {
    d.theta = theta_.back();
    return d;
  }
  // The spline is C² inside (t_front, t_back): the cubic of the knot interval holding t, clamped
  // to the first and last interval when t sits on an end of the piece.
  const size_t last = t_.size() - 2;
  const size_t k = std::min<size_t>(
      last, std::upper_bound(t_.begin(), t_.end(), std::max(t, t_.front())) - t_.begin() - 1);
  const double h = t_[k + 1] - t_[k];
  const double A = (t_[k + 1] - t) / h, B = (t - t_[k]) / h;
  const Vector6& m0 = m_[k];
  const Vector6& m1 = m_[k + 1];
  d.theta = A * theta_[k] + B * theta_[k + 1] +
            ((A * A * A - A) * m0 + (B * B * B - B) * m1) * (h * h / 6);
  d.theta_d =
      (theta_[k + 1] - theta_[k]) / h - (3 * A * A - 1) * h / 6 * m0 + (3 * B * B - 1) * h / 6 * m1;
  d.theta_dd = A * m0 + B * m1;
  return d;
}

absl::StatusOr<HoldTrajectory> HoldTrajectory::Create(std::vector<Vector6> theta, double hold) {
  if (theta.empty()) return absl::InvalidArgumentError("trajectory: needs at least 1 position");
  if (!(std::isfinite(hold) && hold > 0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("trajectory: hold must be finite and > 0, got %g", hold));
  }
  for (size_t j = 0; j < theta.size(); ++j) {
    if (!theta[j].allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrFormat("trajectory: position %d is not finite", j + 1));
    }
  }
  return HoldTrajectory(std::move(theta), hold);
}

void SplineTrajectory::AppendBreakPoints(double t_end, std::vector<double>& out) const {
  for (double t : {t_.front(), t_.back()}) {
    if (t > 0 && t < t_end) out.push_back(t);
  }
}

Desired HoldTrajectory::Evaluate(double, double t_piece) const {
  const double j = std::floor(t_piece / hold_);
  const double last = static_cast<double>(theta_.size() - 1);
  Desired d;
  d.theta = theta_[static_cast<size_t>(std::clamp(j, 0.0, last))];
  return d;
}

void HoldTrajectory::AppendBreakPoints(double t_end, std::vector<double>& out) const {
  for (size_t j = 1; j < theta_.size(); ++j) {
    const double t = static_cast<double>(j) * hold_;
    if (t >= t_end) break;
    out.push_back(t);
  }
}

}  // namespace pumatune::sim

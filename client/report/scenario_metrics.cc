#include "client/report/scenario_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace pumatune::cli::report {

RunKind KindOf(const sim::Scenario& scenario, const Trace& trace) {
  if (!scenario.disturbances.empty()) return RunKind::kDisturbance;
  for (size_t k = 2; k < trace.rows.size(); ++k) {
    for (int j = 0; j < robot::kDof; ++j) {
      if (trace.rows[k][kThetaD + j] != trace.rows[1][kThetaD + j]) return RunKind::kTracking;
    }
  }
  return RunKind::kStep;
}

TrackingMetrics Tracking(const Trace& trace) {
  TrackingMetrics m;
  const std::vector<std::vector<double>>& rows = trace.rows;
  const size_t n = rows.size();
  if (n < 3) return m;
  const double dt = rows[1][kT] - rows[0][kT];
  const size_t max_lag = std::min(static_cast<size_t>(std::lround(kMaxLag / dt)), n / 2);
  for (int j = 0; j < robot::kDof; ++j) {
    double sum2 = 0, lo = INFINITY, hi = -INFINITY;
    for (const std::vector<double>& r : rows) {
      const double eps = r[kThetaD + j] - r[kQ + j];
      sum2 += eps * eps;
      m.max_eps[j] = std::max(m.max_eps[j], std::abs(eps));
      lo = std::min(lo, r[kThetaD + j]);
      hi = std::max(hi, r[kThetaD + j]);
    }
    m.rms_eps[j] = std::sqrt(sum2 / n);
    // Crossings of the mid-range (not the mean, which a part period biases): c crossings span
    // c − 1 half periods between the first and the last.
    const double mid = (lo + hi) / 2;
    int crossings = 0;
    double first = 0, last = 0;
    for (size_t k = 1; k < n; ++k) {
      if ((rows[k][kThetaD + j] > mid) != (rows[k - 1][kThetaD + j] > mid)) {
        if (crossings++ == 0) first = rows[k][kT];
        last = rows[k][kT];
      }
    }
    m.frequency[j] = crossings >= 3 && hi > lo ? (crossings - 1) / (2 * (last - first)) : 0;
    // The correlation coefficient of θd(t) and q(t + d) over their overlap: 1 at a pure delay.
    double best = -INFINITY;
    for (size_t d = 0; d <= max_lag; ++d) {
      const double count = static_cast<double>(n - d);
      double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
      for (size_t k = 0; k + d < n; ++k) {
        const double x = rows[k][kThetaD + j], y = rows[k + d][kQ + j];
        sx += x;
        sy += y;
        sxy += x * y;
        sxx += x * x;
        syy += y * y;
      }
      const double var = (count * sxx - sx * sx) * (count * syy - sy * sy);
      if (var <= 0) continue;
      const double r = (count * sxy - sx * sy) / std::sqrt(var);
      if (r > best) {
        best = r;
        m.lag[j] = d * dt;
      }
    }
  }
  return m;
}

DisturbanceMetrics Disturbance(const Trace& disturbed, const Trace& undisturbed, double load_end) {
  DisturbanceMetrics m;
  const size_t n = std::min(disturbed.rows.size(), undisturbed.rows.size());
  if (n == 0) return m;
  const double t_end = disturbed.rows[n - 1][kT];
  for (int j = 0; j < robot::kDof; ++j) {
    for (size_t k = 0; k < n; ++k) {
      m.peak_deviation[j] = std::max(
          m.peak_deviation[j], std::abs(disturbed.rows[k][kQ + j] - undisturbed.rows[k][kQ + j]));
    }
    const double band = std::max(kRecovered * m.peak_deviation[j], kRecoveryFloor);
    double last_outside = load_end;
    bool outside_at_end = false;
    for (size_t k = 0; k < n; ++k) {
      const double deviation = std::abs(disturbed.rows[k][kQ + j] - undisturbed.rows[k][kQ + j]);
      outside_at_end = deviation > band;
      if (outside_at_end) last_outside = std::max(last_outside, disturbed.rows[k][kT]);
    }
    m.recovered[j] = !outside_at_end;
    m.recovery[j] = std::min(last_outside, t_end) - load_end;
  }
  return m;
}

}  // namespace pumatune::cli::report

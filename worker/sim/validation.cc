#include "worker/sim/validation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <thread>
#include <tuple>
#include <utility>

#include "worker/sim/scenario.h"
#include "worker/sim/trace.h"

namespace pumatune::sim {
namespace {

constexpr double kLongRun = 20;      // s
constexpr double kGrowthWindow = 5;  // s
constexpr double kRecoveryBand = 0.02;

// θd − q and q at every sample.
class ErrorTrace final : public TraceSink {
 public:
  void Record(const TraceRow& row) override {
    t.push_back(row.t);
    q.push_back(row.q);
    error.push_back(row.signals.desired.theta - row.q);
  }
  std::vector<double> t;
  std::vector<Vector6> q, error;
};

// RMS of ‖e‖ over the samples with t in [t0, t1).
double WindowRms(const ErrorTrace& trace, double t0, double t1) {
  double sum = 0;
  long n = 0;
  for (size_t k = 0; k < trace.t.size(); ++k) {
    if (trace.t[k] >= t0 && trace.t[k] < t1) {
      sum += trace.error[k].squaredNorm();
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

double Recovery(const ErrorTrace& disturbed, const ErrorTrace& undisturbed, const Scenario& s) {
  const double t_start = s.disturbances.front().t_start;
  Vector6 band = (kRecoveryBand * (s.trajectory->At(s.duration).theta - s.q0).cwiseAbs())
                     .unaryExpr([](double b) { return b > 0 ? b : 1e-3; });
  if (disturbed.t.size() != undisturbed.t.size()) return s.duration - t_start;  // one stopped
  double last_outside = t_start;
  for (size_t k = 0; k < disturbed.t.size(); ++k) {
    if (disturbed.t[k] < t_start) continue;
    const Vector6 gap = (disturbed.q[k] - undisturbed.q[k]).cwiseAbs();
    if ((gap.array() > band.array()).any()) last_outside = disturbed.t[k];
  }
  return last_outside - t_start;
}

// The plant and actuators of a case: a disturbance run's recovery is measured against the step
// run with the same.
std::tuple<ActuatorMode, double, double> PlantKey(const ValidationCase& c) {
  return {c.actuators, c.variant.payload_kg, c.variant.friction_scale};
}

// One case's row, without its recovery, and the trace a step or disturbance run keeps for it.
struct CaseRun {
  ValidationRow row;
  Scenario scenario;
  ErrorTrace trace;
};

absl::StatusOr<CaseRun> RunCase(const robot::Model& nominal, const control::MracGains& gains,
                                const SimOptions& against_xm, const ValidationCase& c) {
  absl::StatusOr<Scenario> scenario = BuiltinScenario(c.scenario, nominal.gravity().norm());
  if (!scenario.ok()) return scenario.status();
  scenario->duration = c.duration;
  scenario->actuators.mode = c.actuators;
  const robot::Model plant = robot::ApplyVariant(nominal, c.variant);
  ErrorTrace trace;
  absl::StatusOr<SimResult> result = Simulate(plant, *scenario, gains, against_xm, &trace);
  if (!result.ok()) return result.status();
  CaseRun run;
  run.scenario = *std::move(scenario);
  run.trace = std::move(trace);
  const Diagnostics& d = result->diagnostics;
  ValidationRow& row = run.row;
  row.run = c;
  row.J = result->J;
  for (const Vector6& e : run.trace.error) {
    row.rms_error += e.cwiseAbs2();
    row.max_error = row.max_error.cwiseMax(e.cwiseAbs());
  }
  row.rms_error = (row.rms_error / std::max<size_t>(1, run.trace.error.size())).cwiseSqrt();
  row.peak_torque = d.max_tau.cwiseQuotient(run.scenario.actuators.Scale(plant));
  row.saturation_fraction = d.saturation_fraction;
  row.overshoot = d.overshoot.maxCoeff();
  row.settling = d.settling_time.maxCoeff();
  row.diverged = d.diverged;
  row.stiff = d.stiff;
  if (c.duration >= 3 * kGrowthWindow) {
    const double early = WindowRms(run.trace, 0, kGrowthWindow);
    row.growth =
        early > 0 ? WindowRms(run.trace, c.duration - kGrowthWindow, c.duration + 1) / early : 0.0;
  }
  if (c.scenario != "step" && c.scenario != "disturbance") run.trace = ErrorTrace();
  return run;
}

}  // namespace

std::vector<ValidationCase> ValidationSet() {
  std::vector<ValidationCase> set;
  for (const char* scenario : {"step", "sinusoid", "disturbance"}) {
    for (ActuatorMode actuators : {ActuatorMode::kUnlimited, ActuatorMode::kTable4}) {
      for (double payload : {0.0, 1.25, 2.5}) {
        for (double friction : {0.8, 1.2}) {
          ValidationCase c{scenario, 5.0, actuators, {}};
          c.variant.payload_kg = payload;
          if (payload > 0) c.variant.payload_offset.z() = kValidationPayloadOffsetZ;
          c.variant.friction_scale = friction;
          set.push_back(c);
        }
      }
    }
  }
  for (ActuatorMode actuators : {ActuatorMode::kUnlimited, ActuatorMode::kTable4}) {
    set.push_back({"sinusoid", kLongRun, actuators, {}});
  }
  return set;
}

absl::StatusOr<std::vector<ValidationRow>> Validate(const robot::Model& nominal,
                                                    const control::MracGains& gains,
                                                    const SimOptions& options, int threads) {
  SimOptions against_xm = options;
  against_xm.fitness_reference = FitnessReference::kReferenceModel;
  // The cases are independent: one thread per core takes the next until none is left, each
  // writing its own slot, so the rows are the same whatever the number of threads.
  const std::vector<ValidationCase> set = ValidationSet();
  std::vector<absl::StatusOr<CaseRun>> runs(set.size());
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t k = next++; k < set.size(); k = next++) {
      runs[k] = RunCase(nominal, gains, against_xm, set[k]);
    }
  };
  const size_t n = std::clamp<size_t>(threads > 0 ? threads : std::thread::hardware_concurrency(),
                                      1, set.size());
  std::vector<std::thread> helpers;
  for (size_t i = 1; i < n; ++i) helpers.emplace_back(work);
  work();
  for (std::thread& helper : helpers) helper.join();

  std::map<std::tuple<ActuatorMode, double, double>, const CaseRun*> steps;
  for (const absl::StatusOr<CaseRun>& run : runs) {
    if (!run.ok()) return run.status();
    const ValidationCase& c = run->row.run;
    if (c.scenario == "step") steps[PlantKey(c)] = &*run;
  }
  std::vector<ValidationRow> rows;
  for (absl::StatusOr<CaseRun>& run : runs) {
    const ValidationCase& c = run->row.run;
    const auto step = steps.find(PlantKey(c));
    if (c.scenario == "disturbance" && step != steps.end()) {
      run->row.recovery = Recovery(run->trace, step->second->trace, run->scenario);
    }
    rows.push_back(std::move(run->row));
  }
  return rows;
}

}  // namespace pumatune::sim

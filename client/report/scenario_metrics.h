// What a control engineer reads off each kind of run (issue 16), from a re-simulation's
// full-rate trace: a step's settling, overshoot and final error (SPEC 4's diagnostics); a
// tracking run's RMS and largest tracking error ε = θd − q and its lag behind θd; a disturbed
// run's largest deviation from the same run without the load and the time it takes to recover.
#pragma once

#include <array>

#include "client/report/resimulation.h"
#include "worker/robot/types.h"
#include "worker/sim/scenario.h"

namespace pumatune::cli::report {

enum class RunKind {
  kStep,         // θd constant after t = 0
  kTracking,     // θd moves (the sinusoid, a custom trajectory)
  kDisturbance,  // a load acts (the disturbance scenario)
};

RunKind KindOf(const sim::Scenario& scenario, const Trace& trace);

struct TrackingMetrics {
  robot::Vector6 rms_eps = robot::Vector6::Zero();  // sqrt(mean ε²), rad
  robot::Vector6 max_eps = robot::Vector6::Zero();  // max |ε|, rad
  // The delay d in [0, kMaxLag] maximising the correlation coefficient of θd(t) and q(t + d): how
  // far q lags, s.
  robot::Vector6 lag = robot::Vector6::Zero();
  // θd's frequency from the crossings of its mid-range (0 when it crosses fewer than 3 times),
  // Hz; with it the lag as a phase, 360° · f · d.
  robot::Vector6 frequency = robot::Vector6::Zero();
};
inline constexpr double kMaxLag = 0.5;  // s
TrackingMetrics Tracking(const Trace& trace);

struct DisturbanceMetrics {
  robot::Vector6 peak_deviation = robot::Vector6::Zero();  // max |q − q_undisturbed|, rad
  // From the load's end to the last time |q − q_undisturbed| exceeds the band, s: kRecovered ×
  // the peak, or kRecoveryFloor if more (a joint the load barely moves has nothing to recover
  // from); the rest of the run, with `recovered` false, if it is outside at the end.
  robot::Vector6 recovery = robot::Vector6::Zero();
  std::array<bool, robot::kDof> recovered{};
};
inline constexpr double kRecovered = 0.05;
inline constexpr double kRecoveryFloor = 1e-6;  // rad
// `undisturbed` is the same scenario without its load, at the same samples.
DisturbanceMetrics Disturbance(const Trace& disturbed, const Trace& undisturbed, double load_end);

}  // namespace pumatune::cli::report

// Validation of tuned gains on a set of runs they were not tuned on (issue "Tuning a control
// engineer would deploy"): the three paper scenarios × {unlimited, Table 4} × payload {0, 1.25,
// 2.5 kg} × friction {0.8, 1.2}, plus a 20 s sinusoid per actuator mode on the nominal plant.
// Errors are measured against θd (what the arm is asked to do), J against the reference model.
// Units: s, rad, kg, and torques as fractions of τmax (Actuators::Scale).
#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "worker/robot/model.h"
#include "worker/robot/variant.h"
#include "worker/sim/simulator.h"

namespace pumatune::sim {

struct ValidationCase {
  std::string scenario;  // a built-in scenario's name
  double duration = 5;   // s
  ActuatorMode actuators = ActuatorMode::kUnlimited;
  robot::PlantVariant variant;
};

// The set above, in a fixed order: scenario, then actuators, payload, friction; the two 20 s
// sinusoids last.
std::vector<ValidationCase> ValidationSet();

// The payload of the validation set's variants: at this offset along the flange's z axis, m.
inline constexpr double kValidationPayloadOffsetZ = 0.05;

struct ValidationRow {
  ValidationCase run;
  double J = 0;  // against the reference model xm (SPEC 4), or the stop penalty
  Vector6 rms_error = Vector6::Zero();    // RMS of θd − q, rad
  Vector6 max_error = Vector6::Zero();    // max |θd − q|, rad
  Vector6 peak_torque = Vector6::Zero();  // max |τ_cmd| / τmax
  Vector6 saturation_fraction = Vector6::Zero();
  double overshoot = 0;  // the largest joint's, %
  double settling = 0;   // the slowest joint's 2 % settling time, s
  bool diverged = false, stiff = false;
  // A run of 15 s or more: RMS of ‖θd − q‖ over the last 5 s / over the first 5 s; else 0.
  double growth = 0;
  // A disturbance run: the time from the disturbance's start until q stays within 2 % of the
  // step's span (1 mrad for a joint that does not move) of the undisturbed run's q on every
  // joint, s; T − t_start when it never returns; else 0.
  double recovery = 0;
};

// Simulates `gains` on every case of the set on `nominal` varied, with the options' reference
// model and adaptation (its fitness reference is ignored: J is against xm), the cases spread over
// `threads` threads (0: one per core); the rows do not depend on it. INVALID_ARGUMENT for
// non-finite gains.
absl::StatusOr<std::vector<ValidationRow>> Validate(const robot::Model& nominal,
                                                    const control::MracGains& gains,
                                                    const SimOptions& options, int threads = 0);

}  // namespace pumatune::sim

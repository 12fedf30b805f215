#include "worker/sim/diagnostics_layout.h"

#include <cassert>
#include <cmath>

namespace pumatune::sim {
namespace {

// The joint fields in layout order, for both directions.
template <typename D>
auto JointFields(D& d) {
  return std::array{&d.rms_error, &d.max_error,           &d.settling_time, &d.overshoot,
                    &d.max_tau,   &d.saturation_fraction, &d.final_error};
}

}  // namespace

void AppendRunDiagnostics(const SimResult& result, double objective, std::vector<double>& out) {
  const Diagnostics& d = result.diagnostics;
  const std::array<double, kScenarioFields> scenario = {
      result.J,
      d.diverged ? 1.0 : 0.0,
      d.stiff ? 1.0 : 0.0,
      d.t_stop,
      static_cast<double>(d.solver.steps_accepted),
      static_cast<double>(d.solver.steps_rejected),
      std::isfinite(d.solver.min_step) ? d.solver.min_step : 0.0,
      d.effort,
      d.torque_rate,
      d.saturation_time,
      objective};
  out.insert(out.end(), scenario.begin(), scenario.end());
  for (const Vector6* field : JointFields(d)) {
    out.insert(out.end(), field->data(), field->data() + robot::kDof);
  }
}

Diagnostics DecodeRunDiagnostics(absl::Span<const double> block) {
  assert(block.size() == static_cast<size_t>(kDiagnosticsPerRun));
  Diagnostics d;
  d.diverged = block[kRunDiverged] != 0;
  d.stiff = block[kRunStiff] != 0;
  d.t_stop = block[kRunTStop];
  d.solver.steps_accepted = static_cast<long>(block[kRunStepsAccepted]);
  d.solver.steps_rejected = static_cast<long>(block[kRunStepsRejected]);
  d.solver.min_step = block[kRunMinStep];
  d.effort = block[kRunEffort];
  d.torque_rate = block[kRunTorqueRate];
  d.saturation_time = block[kRunSaturationTime];
  int k = kScenarioFields;
  for (Vector6* field : JointFields(d)) {
    for (int i = 0; i < robot::kDof; ++i) (*field)[i] = block[k++];
  }
  return d;
}

}  // namespace pumatune::sim

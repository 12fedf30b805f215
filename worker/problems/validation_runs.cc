#include "worker/problems/validation_runs.h"

#include "worker/problems/proto_mapping.h"
#include "worker/problems/tuning_from_proto.h"
#include "worker/problems/tuning_mapping.h"

namespace pumatune::problems {
namespace {

void Assign(const robot::Vector6& v, google::protobuf::RepeatedField<double>* out) {
  out->Assign(v.data(), v.data() + robot::kDof);
}

}  // namespace

v1::Validation ValidationToProto(const std::vector<sim::ValidationRow>& rows) {
  v1::Validation validation;
  for (const sim::ValidationRow& r : rows) {
    v1::ValidationRow& row = *validation.add_rows();
    row.set_scenario(r.run.scenario);
    row.set_duration_s(r.run.duration);
    row.set_actuators(ActuatorModeToProto(r.run.actuators));
    *row.mutable_variant() = PlantVariantToProto(r.run.variant);
    row.set_variant_name(robot::PlantVariantName(r.run.variant));
    row.set_j(r.J);
    Assign(r.rms_error, row.mutable_rms_error());
    Assign(r.max_error, row.mutable_max_error());
    Assign(r.peak_torque, row.mutable_peak_torque());
    Assign(r.saturation_fraction, row.mutable_saturation_fraction());
    row.set_overshoot(r.overshoot);
    row.set_settling_s(r.settling);
    row.set_diverged(r.diverged);
    row.set_stiff(r.stiff);
    row.set_growth(r.growth);
    row.set_recovery_s(r.recovery);
  }
  return validation;
}

absl::StatusOr<v1::Validation> ValidateGains(const robot::Model& model,
                                             const control::MracGains& gains,
                                             const sim::SimOptions& options) {
  absl::StatusOr<std::vector<sim::ValidationRow>> rows = sim::Validate(model, gains, options);
  if (!rows.ok()) return rows.status();
  return ValidationToProto(*rows);
}

absl::StatusOr<v1::Validation> ValidateGenome(const v1::MracTuning& mrac,
                                              const std::vector<double>& genome) {
  absl::StatusOr<Tuning> problem = TuningFromProto(mrac);
  if (!problem.ok()) return problem.status();
  absl::StatusOr<control::MracGains> gains =
      control::GainsFromGenome(problem->problem.parameterization, genome);
  if (!gains.ok()) return gains.status();
  return ValidateGains(problem->model, *gains, problem->problem.options);
}

}  // namespace pumatune::problems

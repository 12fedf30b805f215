#include "client/files/presets.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "worker/control/gains.h"
#include "worker/robot/puma560.h"

namespace pumatune::cli {
namespace {

// Table 5's GA, per island of 70.
void TableFiveGa(uint32_t islands, v1::GaOptions& ga) {
  ga.set_islands(islands);
  ga.set_population_size(70);
  ga.set_elite_count(10);
  ga.set_crossover_fraction(0.8);
  ga.mutable_mutation()->set_kind(v1::MUTATION_KIND_GAUSSIAN);
  v1::MigrationOptions& migration = *ga.mutable_migration();
  migration.set_direction(v1::MIGRATION_DIRECTION_FORWARD);
  migration.set_interval(5);
  migration.set_fraction(0.2);
}

// A spec of that name tuning the diagonal genes on puma560-akb against the reference model, seed 1.
v1::JobSpec DiagonalMrac(const std::string& name) {
  v1::JobSpec spec;
  spec.set_name(name);
  v1::MracTuning& mrac = *spec.mutable_mrac();
  mrac.set_model("puma560-akb");
  mrac.set_parameterization(v1::PARAMETERIZATION_DIAGONAL);
  mrac.set_fitness_reference(v1::FITNESS_REFERENCE_MODEL);
  spec.set_seed(1);
  return spec;
}

v1::JobSpec Paper() {
  v1::JobSpec spec = DiagonalMrac("paper");
  v1::MracTuning& mrac = *spec.mutable_mrac();
  v1::WeightedScenario& step = *mrac.add_scenarios();
  step.set_name("step");
  step.set_weight(1);
  step.set_actuators(v1::ACTUATOR_MODE_UNLIMITED);
  TableFiveGa(1, *spec.mutable_ga());
  spec.mutable_stopping()->set_generations(20);
  return spec;
}

v1::Requirement HardRequirement(v1::RequirementKind kind, double bound) {
  v1::Requirement requirement;
  requirement.set_kind(kind);
  requirement.set_bound(bound);
  return requirement;
}

// Gene bounds from Table 4's tau_max, so that most of the box can meet "peak |tau| <= tau_max"
// (SPEC 2's defaults reach 3000 N·m/rad): per joint Kp in [0, 4 tau_max] N·m/rad, Kv in
// [0, tau_max] N·m·s/rad, Mp in ±2 tau_max N·m/rad, Mv in ±tau_max/2 N·m·s/rad; Ma as SPEC 2;
// the rates log-scale in [1e-2, 1e5].
void AddTorqueScaledBounds(v1::MracTuning& mrac) {
  const robot::Model model = *robot::MakeModel(mrac.model());
  const auto bound = [&](const std::string& name, double lo, double hi, bool log_scale) {
    v1::GeneBound& b = *mrac.add_bounds();
    b.set_name(name);
    b.set_lo(lo);
    b.set_hi(hi);
    b.set_log_scale(log_scale);
  };
  for (int i = 0; i < robot::kDof; ++i) {
    const double tau_max = model.tau_max()[i];
    const std::string joint = std::to_string(i + 1);
    bound("Kp" + joint, 0, 2 * tau_max, false);
    bound("Kv" + joint, 0, tau_max / 2, false);
    bound("Mp" + joint, -tau_max, tau_max, false);
    bound("Mv" + joint, -tau_max / 4, tau_max / 4, false);
  }
  for (const char* rate : control::kRateNames) bound(rate, kDefaultRateLo, kDefaultRateHi, true);
}

v1::JobSpec Default() {
  v1::JobSpec spec = DiagonalMrac("default");
  v1::MracTuning& mrac = *spec.mutable_mrac();
  for (const char* name : {"step", "sinusoid", "disturbance"}) {
    v1::WeightedScenario& scenario = *mrac.add_scenarios();
    scenario.set_name(name);
    scenario.set_weight(1);
    scenario.set_actuators(v1::ACTUATOR_MODE_TABLE4);
    scenario.mutable_terms()->set_tracking(1);
    scenario.mutable_terms()->set_effort(kDefaultEffortWeight);
    *scenario.add_requirements() =
        HardRequirement(v1::REQUIREMENT_KIND_PEAK_TORQUE, kDefaultPeakTorque);
    if (std::string(name) != "sinusoid") {
      *scenario.add_requirements() = HardRequirement(v1::REQUIREMENT_KIND_OVERSHOOT, 5);
      *scenario.add_requirements() =
          HardRequirement(v1::REQUIREMENT_KIND_FINAL_ERROR, kDefaultFinalError);
    }
  }
  mrac.add_variants()->set_payload_kg(0);
  v1::PlantVariant& payload = *mrac.add_variants();
  payload.set_payload_kg(2.5);
  payload.mutable_payload_offset_m()->set_z(kDefaultPayloadOffsetZ);
  mrac.set_aggregation(v1::AGGREGATION_WORST);
  AddTorqueScaledBounds(mrac);
  v1::Adaptation& adaptation = *mrac.mutable_adaptation();
  adaptation.set_project(true);
  adaptation.set_freeze_on_saturation(true);
  adaptation.set_sigma(kDefaultSigma);

  // bench_search's cmaes-n14-clip+ps with the polish's search step, the winner at equal budgets
  // (tests/bench/README.md, "Benchmarks").
  v1::GaOptions& ga = *spec.mutable_ga();
  ga.set_islands(1);
  ga.add_algorithms(v1::ISLAND_ALGORITHM_CMAES);
  ga.set_population_size(kDefaultPopulation);
  ga.set_elite_count(1);
  ga.mutable_cmaes()->set_bounds(v1::BOUND_HANDLING_CLIP);
  ga.mutable_polish()->set_budget_fraction(kDefaultPolishFraction);
  ga.mutable_polish()->set_initial_mesh(kDefaultPolishMesh);
  ga.mutable_polish()->set_combined_search(true);
  v1::Stopping& stopping = *spec.mutable_stopping();
  stopping.set_generations(kDefaultGenerations);
  stopping.set_max_evaluations(kDefaultEvaluations);
  stopping.set_stall_generations(kDefaultGenerations);
  return spec;
}

}  // namespace

std::vector<std::string> PresetNames() { return {"paper", "default"}; }

absl::StatusOr<v1::JobSpec> Preset(const std::string& name) {
  if (name == "paper") return Paper();
  if (name == "default") return Default();
  return absl::InvalidArgumentError(absl::StrCat("--preset: unknown preset '", name, "'; expected ",
                                                 absl::StrJoin(PresetNames(), ", ")));
}

}  // namespace pumatune::cli

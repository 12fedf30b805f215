#include "client/output/job_summary.h"

#include <google/protobuf/util/time_util.h>

#include <utility>
#include <vector>

#include "absl/algorithm/container.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "client/output/fitness_text.h"
#include "client/output/job_state.h"
#include "client/output/text_table.h"
#include "worker/problems/tuning_mapping.h"

namespace pumatune::cli {
namespace {

// An enum value's name in lower case without its prefix: Label("MIGRATION_DIRECTION_FORWARD",
// "MIGRATION_DIRECTION_") is "forward".
std::string Label(std::string name, absl::string_view prefix) {
  if (absl::StartsWith(name, prefix)) name.erase(0, prefix.size());
  return absl::AsciiStrToLower(name);
}

// "J + 0.01 effort", the objective's terms with their weights; "J" alone by default.
std::string TermsSummary(const v1::ObjectiveTerms& terms) {
  const sim::ObjectiveWeights w = problems::TermsFromProto(terms);
  std::vector<std::string> parts;
  for (const auto& [weight, name] : {std::pair<double, const char*>{w.tracking, "J"},
                                     {w.effort, "effort"},
                                     {w.torque_rate, "torque rate"},
                                     {w.saturation, "saturation time"}}) {
    if (weight == 0) continue;
    parts.push_back(weight == 1 ? name : absl::StrCat(FormatNumber(weight), " ", name));
  }
  return absl::StrJoin(parts, " + ");
}

std::string ScenarioSummary(const v1::WeightedScenario& s) {
  std::string summary = absl::StrCat(s.name(), " (weight ", FormatNumber(s.weight()), ", ",
                                     Label(v1::ActuatorMode_Name(s.actuators()), "ACTUATOR_MODE_"));
  if (s.has_terms()) absl::StrAppend(&summary, ", ", TermsSummary(s.terms()));
  for (const v1::Requirement& r : s.requirements()) {
    absl::StatusOr<sim::Requirement> requirement = problems::RequirementFromProto(r);
    if (requirement.ok()) absl::StrAppend(&summary, ", ", sim::RequirementName(*requirement));
  }
  return summary + ")";
}

// ", on nominal and payload 2.5 kg (worst case), adaptation sigma 0.1/s, projection", or "".
std::string RobustnessSummary(const v1::MracTuning& m) {
  std::string summary;
  if (m.variants_size() > 0) {
    std::vector<std::string> plants;
    for (const v1::PlantVariant& v : m.variants()) {
      plants.push_back(robot::PlantVariantName(problems::PlantVariantFromProto(v)));
    }
    absl::StatusOr<sim::Aggregation> aggregation = problems::AggregationFromProto(m.aggregation());
    absl::StrAppend(
        &summary, ", on ", absl::StrJoin(plants, " and "), " (",
        aggregation.ok() && *aggregation == sim::Aggregation::kWorst ? "worst case" : "mean", ")");
  }
  absl::StatusOr<control::AdaptationOptions> adaptation =
      problems::AdaptationFromProto(m.adaptation());
  if (adaptation.ok() && control::AdaptationName(*adaptation) != control::AdaptationName({})) {
    absl::StrAppend(&summary, ", adaptation ", control::AdaptationName(*adaptation));
  }
  return summary;
}

}  // namespace

std::string FormatTimestamp(const google::protobuf::Timestamp& t) {
  if (t.seconds() == 0 && t.nanos() == 0) return "-";
  google::protobuf::Timestamp whole;
  whole.set_seconds(t.seconds());
  std::string text = google::protobuf::util::TimeUtil::ToString(whole);  // 2026-12-12T16:50:04Z
  absl::StrReplaceAll({{"T", " "}, {"Z", ""}}, &text);
  return text;
}

std::string GenerationProgress(const v1::Job& job) {
  if (job.spec().has_path()) {
    return absl::StrCat(job.path().planned(), "/", job.path().points(), " points");
  }
  const uint32_t total = TotalGenerations(job.spec());
  if (!job.has_generation()) return absl::StrCat("-/", total);
  // The hybrid polish's iterations follow the islands' last generation, polish_from - 1, which
  // is before `total` when max evaluations stopped the islands.
  if (job.has_polish_from() && job.polish_from() >= 1 && job.polish_from() <= job.generation()) {
    const uint32_t islands = job.polish_from() - 1;
    return absl::StrCat(islands, "/", total, " + polish ", job.generation() - islands);
  }
  return absl::StrCat(job.generation(), "/", total);
}

std::string BestFitness(const v1::Job& job) {
  if (job.spec().has_path()) {
    if (job.path().planned() == 0) return "-";
    return absl::StrCat("max error ", FormatNumber(1e3 * job.path().max_position_error_m()), " mm");
  }
  if (!job.has_generation()) return "-";
  return FormatFitness(job.best_fitness(), EncodesViolation(job.spec()));
}

std::string VerificationSummary(const v1::Verification& v) {
  return absl::StrFormat("%s: J = %s at tolerances 100 times tighter, %s %% from the best's %s",
                         v.verified() ? "yes" : "NO (unverified)", FormatNumber(v.fitness_verify()),
                         FormatNumber(100 * v.rel_diff()), FormatNumber(v.fitness()));
}

std::string ProblemSummary(const v1::JobSpec& spec) {
  if (spec.has_benchmark()) {
    const v1::BenchmarkProblem& b = spec.benchmark();
    return absl::StrFormat("benchmark: %s, %d genes in [%s, %s]",
                           Label(v1::BenchmarkFunction_Name(b.function()), "BENCHMARK_FUNCTION_"),
                           b.dimension(), FormatNumber(b.lo()), FormatNumber(b.hi()));
  }
  if (spec.has_path()) {
    const v1::PathPlanning& p = spec.path();
    const std::string path =
        p.waypoints_size() > 0
            ? absl::StrCat(p.waypoints_size(), " given points")
            : absl::StrCat(Label(v1::PathShape_Name(p.shape()), "PATH_SHAPE_"), " of ", p.points(),
                           " points (", FormatNumber(p.size_m()), " m)");
    return absl::StrCat(
        "path planning: ", path, ", ", p.model(), ", tolerance ",
        FormatNumber(1e3 * p.tolerance_m()), " mm, ",
        Label(v1::TrackingMode_Name(p.mode()), "TRACKING_MODE_"),
        p.gains_size() > 0 ? absl::StrCat(", ", p.gains_size(), " gains") : ", hand-set gains",
        p.gains_from_job() != 0 ? absl::StrCat(" of job ", p.gains_from_job()) : "");
  }
  if (!spec.has_mrac()) return "none";
  const v1::MracTuning& m = spec.mrac();
  std::vector<std::string> scenarios;
  for (const v1::WeightedScenario& s : m.scenarios()) scenarios.push_back(ScenarioSummary(s));
  std::string summary =
      absl::StrCat("MRAC tuning: ", m.model(), ", ",
                   Label(v1::Parameterization_Name(m.parameterization()), "PARAMETERIZATION_"),
                   ", scenarios ", absl::StrJoin(scenarios, ", "));
  if (m.bounds_size() > 0) absl::StrAppend(&summary, ", ", m.bounds_size(), " bounds overridden");
  return summary + RobustnessSummary(m);
}

std::string GaSummary(const v1::JobSpec& spec) {
  const v1::GaOptions& ga = spec.ga();
  const v1::MigrationOptions& migration = ga.migration();
  const uint32_t islands = ga.islands();
  // Clip, MATLAB's, is not shown: "gaussian mutation, reflect at bounds".
  std::string mutation = absl::StrCat(
      Label(v1::MutationKind_Name(ga.mutation().kind()), "MUTATION_KIND_"), " mutation");
  const std::string bounds =
      Label(v1::BoundHandling_Name(ga.mutation().bounds()), "BOUND_HANDLING_");
  if (bounds != "clip") absl::StrAppend(&mutation, ", ", bounds, " at bounds");
  const bool nsga2 = ga.algorithms_size() > 0 && ga.algorithms(0) == v1::ISLAND_ALGORITHM_NSGA2;
  // Elites, crossover and mutation are the GA islands' alone; migration needs two islands.
  const bool any_ga =
      ga.algorithms().empty() || absl::c_any_of(ga.algorithms(), [](int a) {
        return a == v1::ISLAND_ALGORITHM_GA || a == v1::ISLAND_ALGORITHM_UNSPECIFIED;
      });
  std::string summary = absl::StrFormat("%d %s × %d", islands, islands == 1 ? "island" : "islands",
                                        ga.population_size());
  if (any_ga) {
    absl::StrAppend(&summary, absl::StrFormat(", %d elites, crossover %s, %s", ga.elite_count(),
                                              FormatNumber(ga.crossover_fraction()), mutation));
  }
  if (islands > 1) {
    absl::StrAppend(&summary,
                    absl::StrFormat(", migration %s %s every %d",
                                    Label(v1::MigrationDirection_Name(migration.direction()),
                                          "MIGRATION_DIRECTION_"),
                                    FormatNumber(migration.fraction()), migration.interval()));
  }
  if (nsga2) {
    const v1::Nsga2Options& n = ga.nsga2();
    absl::StrAppend(&summary, "; NSGA-II islands on ", absl::StrJoin(ga.objectives(), ", "),
                    " (SBX eta ", FormatNumber(n.eta_c()), ", mutation eta ",
                    FormatNumber(n.eta_m()), ")");
  } else if (ga.algorithms_size() > 0) {
    std::vector<std::string> algorithms;
    for (int a : ga.algorithms()) {
      algorithms.push_back(Label(v1::IslandAlgorithm_Name(static_cast<v1::IslandAlgorithm>(a)),
                                 "ISLAND_ALGORITHM_"));
    }
    absl::StrAppend(&summary, "; islands ", absl::StrJoin(algorithms, ", "));
    const v1::CmaesOptions& cmaes = ga.cmaes();
    // Lambda 0 stands for 4 + floor(3 ln n), derived from the genes: FillDefaults leaves it.
    if (absl::c_linear_search(ga.algorithms(), v1::ISLAND_ALGORITHM_CMAES)) {
      absl::StrAppend(&summary, " (CMA-ES lambda ",
                      cmaes.lambda() == 0 ? "4 + 3 ln n" : absl::StrCat(cmaes.lambda()),
                      ", sigma0 ", FormatNumber(cmaes.sigma0()),
                      cmaes.bounds() == v1::BOUND_HANDLING_CLIP ? ", clipped to the bounds" : "",
                      ")");
    }
  }
  if (ga.polish().budget_fraction() > 0) {
    absl::StrAppend(&summary, "; then a pattern-search polish with ",
                    FormatNumber(100 * ga.polish().budget_fraction()), " % of the evaluations");
    if (ga.polish().has_initial_mesh()) {
      absl::StrAppend(&summary, " from mesh ", FormatNumber(ga.polish().initial_mesh()));
    }
    if (ga.polish().combined_search()) absl::StrAppend(&summary, " and a combined search step");
  }
  if (ga.verify() == v1::VERIFY_POLICY_NONE) absl::StrAppend(&summary, "; results unverified");
  if (ga.verify() == v1::VERIFY_POLICY_ALL) {
    absl::StrAppend(&summary, "; every result verified by a second worker");
  }
  return summary;
}

std::string StoppingSummary(const v1::JobSpec& spec) {
  const v1::Stopping& stopping = spec.stopping();
  std::string summary =
      absl::StrFormat("%d generations%s, stall %d, tolerance %s", TotalGenerations(spec),
                      spec.has_path() ? " per point" : "", stopping.stall_generations(),
                      FormatNumber(stopping.function_tolerance()));
  if (stopping.stall_test() == v1::STALL_TEST_RELATIVE) absl::StrAppend(&summary, " (relative)");
  if (stopping.has_fitness_limit()) {
    absl::StrAppend(&summary, ", fitness limit ", FormatNumber(stopping.fitness_limit()));
  }
  if (stopping.max_evaluations() > 0) {
    absl::StrAppend(&summary, ", at most ", stopping.max_evaluations(), " evaluations");
  }
  if (stopping.max_time_s() > 0) {
    absl::StrAppend(&summary, ", at most ", FormatNumber(stopping.max_time_s()), " s");
  }
  return summary;
}

std::string SeedSummary(const v1::SeedFrom& seed_from) {
  const std::string source = absl::StrCat("seeded from job ", seed_from.job_id(), "'s ");
  if (seed_from.kind() == v1::SEED_KIND_BEST) {
    return absl::StrCat(source, seed_from.count(), " best");
  }
  return absl::StrCat(source, "final population (", seed_from.count(),
                      seed_from.count() == 1 ? " row)" : " rows)");
}

std::string PathResultSummary(const v1::PathSummary& path) {
  std::string summary = absl::StrFormat(
      "%d/%d points, %d outside the tolerance, error max %.3g mm RMS %.3g mm, planning %.3g s",
      path.planned(), path.points(), path.outside_tolerance(), 1e3 * path.max_position_error_m(),
      1e3 * path.rms_position_error_m(), path.planning_time_s());
  if (path.tracked()) {
    absl::StrAppend(&summary,
                    absl::StrFormat("; tracked: deviation max %.3g mm RMS %.3g mm",
                                    1e3 * path.max_deviation_m(), 1e3 * path.rms_deviation_m()));
    if (path.diverged()) {
      absl::StrAppend(&summary, absl::StrFormat(" until the closed loop diverged at t = %g s",
                                                path.tracked_s()));
    }
  }
  return summary;
}

}  // namespace pumatune::cli

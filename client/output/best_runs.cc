#include "client/output/best_runs.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/output/fitness_text.h"
#include "client/output/text_table.h"
#include "worker/problems/tuning_from_proto.h"
#include "worker/sim/tuning.h"

namespace pumatune::cli {

absl::StatusOr<std::string> BestRunsTable(const v1::MracTuning& mrac, const v1::Individual& best) {
  absl::StatusOr<problems::Tuning> problem = problems::TuningFromProto(mrac);
  if (!problem.ok()) return problem.status();
  const sim::TuningProblem& tuning = problem->problem;
  const size_t size = sim::DiagnosticNames(tuning).size();
  if (static_cast<size_t>(best.diagnostics_size()) != size) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the best individual has ", best.diagnostics_size(), " diagnostics, expected ", size));
  }
  const int variants = sim::VariantCount(tuning);
  TextTable table({"scenario", "plant", "J", "effort (s)", "torque rate (1/s)", "saturated (s)",
                   "objective", "violations"});
  int run = 0;
  // Requirement violations follow the runs' blocks, in run order.
  int violation = static_cast<int>(tuning.scenarios.size()) * variants * sim::kDiagnosticsPerRun;
  for (size_t k = 0; k < tuning.scenarios.size(); ++k) {
    const sim::WeightedScenario& ws = tuning.scenarios[k];
    for (int v = 0; v < variants; ++v, ++run) {
      const auto at = [&](int field) {
        return best.diagnostics(run * sim::kDiagnosticsPerRun + field);
      };
      std::vector<std::string> violations;
      for (const sim::Requirement& r : ws.requirements) {
        violations.push_back(absl::StrCat(sim::RequirementName(r), ": ",
                                          FormatNumber(best.diagnostics(violation++))));
      }
      table.AddRow(
          {absl::StrCat(ws.scenario.name, " [", k, "]"),
           tuning.variants.empty() ? "nominal" : robot::PlantVariantName(tuning.variants[v]),
           FormatNumber(at(sim::kRunJ)), FormatNumber(at(sim::kRunEffort)),
           FormatNumber(at(sim::kRunTorqueRate)), FormatNumber(at(sim::kRunSaturationTime)),
           FormatNumber(at(sim::kRunObjective)),
           violations.empty() ? "-" : absl::StrJoin(violations, "; ")});
    }
  }
  return absl::StrCat(table.Format(), "objective ", FormatNumber(best.diagnostics(size - 2)),
                      ", hard violation ", FormatNumber(best.diagnostics(size - 1)), ": ",
                      HardViolation(best.fitness()) ? "infeasible" : "feasible", "\n");
}

}  // namespace pumatune::cli

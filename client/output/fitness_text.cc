#include "client/output/fitness_text.h"

#include "absl/strings/str_cat.h"
#include "client/output/text_table.h"
#include "worker/sim/tuning.h"

namespace pumatune::cli {

bool EncodesViolation(const v1::JobSpec& spec) { return spec.has_mrac(); }

std::optional<double> HardViolation(double fitness) {
  // A feasible objective is capped at kInfeasible itself: only above it is there a violation.
  if (!(fitness > sim::kInfeasible)) return std::nullopt;
  return fitness / sim::kInfeasible - 1;
}

std::string FormatFitness(double fitness, bool encoded) {
  const std::optional<double> violation = encoded ? HardViolation(fitness) : std::nullopt;
  if (!violation) return FormatNumber(fitness);
  return absl::StrCat("infeasible, violation ", FormatNumber(*violation));
}

std::array<std::string, 4> IslandCells(const v1::IslandStats& island, bool encoded) {
  if (!encoded || !HardViolation(island.worst())) {
    return {FormatNumber(island.best()), FormatNumber(island.mean()), FormatNumber(island.worst()),
            FormatNumber(island.std())};
  }
  const bool all_infeasible = HardViolation(island.best()).has_value();
  return {FormatFitness(island.best(), true), all_infeasible ? "infeasible" : "-", "infeasible",
          "-"};
}

}  // namespace pumatune::cli

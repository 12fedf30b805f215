#include "server/jobs/spec/objectives_spec.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "server/jobs/spec/spec_errors.h"
#include "worker/problems/benchmark.h"
#include "worker/sim/tuning.h"

namespace pumatune::server {
namespace {

constexpr double kWorst = std::numeric_limits<double>::max();

// Objective j = sum_k weight_k * aggregate over indices[k] of diagnostics (one index per plant);
// a single diagnostic is one scenario of weight 1 and one index.
struct Term {
  std::vector<std::vector<int>> indices;
  std::vector<double> weights;
  bool worst = false;
};

double Value(const Term& term, absl::Span<const double> d) {
  double total = 0;
  for (size_t k = 0; k < term.indices.size(); ++k) {
    double aggregate = term.worst ? -std::numeric_limits<double>::infinity() : 0.0;
    for (int i : term.indices[k]) {
      aggregate = term.worst ? std::max(aggregate, d[i])
                             : aggregate + d[i] / static_cast<double>(term.indices[k].size());
    }
    total += term.weights[k] * aggregate;
  }
  return total;
}

ga::ObjectiveFn MakeFn(std::vector<Term> terms, int violation_index, size_t size) {
  return [terms = std::move(terms), violation_index, size](
             absl::Span<const double> d, absl::Span<double> f, double& violation) {
    if (d.size() < size) {
      std::fill(f.begin(), f.end(), kWorst);
      violation = violation_index >= 0 ? kWorst : 0.0;
      return;
    }
    for (size_t j = 0; j < terms.size(); ++j) f[j] = Value(terms[j], d);
    violation = violation_index >= 0 ? d[violation_index] : 0.0;
  };
}

absl::Status CheckNames(const v1::GaOptions& ga) {
  const int n = ga.objectives_size();
  if (n < 2 || n > kMaxObjectives) {
    return Invalid("ga.objectives", absl::StrFormat("nsga2 islands need 2 to %d objectives, got %d",
                                                    kMaxObjectives, n));
  }
  absl::flat_hash_set<std::string> seen;
  for (int j = 0; j < n; ++j) {
    if (!seen.insert(ga.objectives(j)).second) {
      return Invalid(absl::StrCat("ga.objectives[", j, "]"),
                     absl::StrCat("\"", ga.objectives(j), "\" is named twice"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<JobObjectives> MracObjectives(const v1::JobSpec& spec,
                                             const sim::TuningProblem& problem) {
  const std::vector<std::string> names = sim::DiagnosticNames(problem);
  const int variants = sim::VariantCount(problem);
  const bool worst = problem.aggregation == sim::Aggregation::kWorst;
  JobObjectives out;
  std::vector<Term> terms;
  for (int j = 0; j < spec.ga().objectives_size(); ++j) {
    const std::string& name = spec.ga().objectives(j);
    Term term;
    if (std::find(std::begin(kObjectiveTotals), std::end(kObjectiveTotals), name) !=
        std::end(kObjectiveTotals)) {
      // The field's offset within a run's block, from the first run's names ("step[0].J").
      const auto field = std::find_if(
          names.begin(), names.begin() + sim::kScenarioFields,
          [&](const std::string& n) { return absl::EndsWith(n, absl::StrCat(".", name)); });
      const int offset = static_cast<int>(field - names.begin());
      term.worst = worst;
      for (size_t k = 0; k < problem.scenarios.size(); ++k) {
        std::vector<int> runs;
        for (int v = 0; v < variants; ++v) {
          runs.push_back((static_cast<int>(k) * variants + v) * sim::kDiagnosticsPerRun + offset);
        }
        term.indices.push_back(std::move(runs));
        term.weights.push_back(problem.scenarios[k].weight);
      }
    } else {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) {
        return Invalid(
            absl::StrCat("ga.objectives[", j, "]"),
            absl::StrCat("unknown objective \"", name, "\"; name a total (",
                         absl::StrJoin(kObjectiveTotals, ", "), ") or a diagnostic such as \"",
                         names[sim::kScenarioFields], "\" (pumatune show lists them)"));
      }
      term.indices = {{static_cast<int>(it - names.begin())}};
      term.weights = {1.0};
    }
    terms.push_back(std::move(term));
    out.names.push_back(name);
  }
  bool hard = false;
  for (const sim::WeightedScenario& ws : problem.scenarios) {
    for (const sim::Requirement& r : ws.requirements) hard = hard || r.hard;
  }
  const int violation = hard ? static_cast<int>(names.size()) - 1 : -1;  // "hard_violation"
  out.multi_objective.count = static_cast<int>(terms.size());
  out.multi_objective.objectives = MakeFn(std::move(terms), violation, names.size());
  return out;
}

absl::StatusOr<JobObjectives> Zdt1Objectives(const v1::GaOptions& ga) {
  JobObjectives out;
  std::vector<Term> terms;
  for (int j = 0; j < ga.objectives_size(); ++j) {
    const std::string& name = ga.objectives(j);
    const auto it = std::find_if(problems::kZdt1Objectives.begin(), problems::kZdt1Objectives.end(),
                                 [&](const char* n) { return name == n; });
    if (it == problems::kZdt1Objectives.end()) {
      return Invalid(absl::StrCat("ga.objectives[", j, "]"),
                     absl::StrCat("unknown objective \"", name, "\"; ZDT1 has f1 and f2"));
    }
    terms.push_back({{{static_cast<int>(it - problems::kZdt1Objectives.begin())}}, {1.0}});
    out.names.push_back(name);
  }
  out.multi_objective.count = static_cast<int>(terms.size());
  out.multi_objective.objectives = MakeFn(std::move(terms), -1, problems::kZdt1Objectives.size());
  return out;
}

}  // namespace

absl::StatusOr<JobObjectives> ObjectivesFromSpec(const v1::JobSpec& spec,
                                                 const problems::Tuning* mrac) {
  if (absl::Status s = CheckNames(spec.ga()); !s.ok()) return s;
  switch (spec.problem_case()) {
    case v1::JobSpec::kMrac:
      return MracObjectives(spec, mrac->problem);
    case v1::JobSpec::kBenchmark:
      if (spec.benchmark().function() == v1::BENCHMARK_FUNCTION_ZDT1) {
        return Zdt1Objectives(spec.ga());
      }
      return Invalid("ga.objectives",
                     "this benchmark has one objective; a multi-objective benchmark job needs "
                     "function ZDT1");
    default:
      return Invalid("ga.objectives", "a path job has no objectives to choose");
  }
}

}  // namespace pumatune::server

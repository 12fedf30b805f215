#include "client/output/pareto_rows.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/output/fitness_text.h"
#include "client/output/text_table.h"

namespace pumatune::cli {
namespace {

std::string ExactText(double x) { return absl::StrFormat("%.17g", x); }

bool AnyViolation(const v1::GetParetoFrontResponse& front) {
  for (const v1::ParetoPoint& p : front.points()) {
    if (p.violation() > 0) return true;
  }
  return false;
}

}  // namespace

std::string PickLabel(const v1::GetParetoFrontRequest& request) {
  if (request.pick_weights().empty()) return "knee";
  std::vector<std::string> weights;
  for (double w : request.pick_weights()) weights.push_back(FormatNumber(w));
  return absl::StrCat("weights ", absl::StrJoin(weights, ", "));
}

std::string ParetoTable(int64_t job_id, const v1::GetParetoFrontResponse& front,
                        const std::string& pick) {
  std::string out = absl::StrFormat(
      "job %d, generation %d: %d points on the Pareto front of %s; * marks the %s pick\n", job_id,
      front.generation(), front.points_size(), absl::StrJoin(front.objective_names(), ", "), pick);
  const bool violation = AnyViolation(front);
  if (violation) out += "no point meets every hard requirement: this is the least-violating set\n";
  std::vector<std::string> header = {"", "island", "born"};
  header.insert(header.end(), front.objective_names().begin(), front.objective_names().end());
  if (violation) header.push_back("violation");
  header.push_back("fitness");
  TextTable table(header);
  for (int i = 0; i < front.points_size(); ++i) {
    const v1::ParetoPoint& p = front.points(i);
    std::vector<std::string> row = {i == static_cast<int>(front.picked()) ? "*" : "",
                                    absl::StrCat(p.individual().island()), absl::StrCat(p.born())};
    for (double f : p.objectives()) row.push_back(FormatNumber(f));
    if (violation) row.push_back(FormatNumber(p.violation()));
    // Only an MRAC job has hard requirements, and a point that violates them a penalty for its
    // fitness (fitness_text.h).
    row.push_back(FormatFitness(p.individual().fitness(), p.violation() > 0));
    table.AddRow(std::move(row));
  }
  return out + table.Format();
}

std::string ParetoCsv(const v1::GetParetoFrontResponse& front) {
  std::vector<std::string> header = {"picked", "id", "island", "fitness", "violation"};
  header.insert(header.end(), front.objective_names().begin(), front.objective_names().end());
  header.insert(header.end(), front.gene_names().begin(), front.gene_names().end());
  std::string csv = absl::StrJoin(header, ",") + "\n";
  for (int i = 0; i < front.points_size(); ++i) {
    const v1::ParetoPoint& p = front.points(i);
    std::vector<std::string> row = {i == static_cast<int>(front.picked()) ? "1" : "0",
                                    absl::StrCat(p.individual().id()),
                                    absl::StrCat(p.individual().island()),
                                    ExactText(p.individual().fitness()), ExactText(p.violation())};
    for (double f : p.objectives()) row.push_back(ExactText(f));
    for (double g : p.gains()) row.push_back(ExactText(g));
    csv += absl::StrJoin(row, ",") + "\n";
  }
  return csv;
}

nlohmann::ordered_json ParetoJson(int64_t job_id, const v1::GetParetoFrontResponse& front,
                                  const std::string& pick) {
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const v1::ParetoPoint& p : front.points()) {
    nlohmann::ordered_json objectives, genes;
    for (int j = 0; j < p.objectives_size() && j < front.objective_names_size(); ++j) {
      objectives[front.objective_names(j)] = p.objectives(j);
    }
    for (int g = 0; g < p.gains_size() && g < front.gene_names_size(); ++g) {
      genes[front.gene_names(g)] = p.gains(g);
    }
    points.push_back({{"id", p.individual().id()},
                      {"island", p.individual().island()},
                      {"born", p.born()},
                      {"fitness", p.individual().fitness()},
                      {"violation", p.violation()},
                      {"objectives", objectives},
                      {"genes", genes}});
  }
  return {
      {"job", job_id}, {"generation", front.generation()}, {"objectives", front.objective_names()},
      {"pick", pick},  {"picked", front.picked()},         {"points", points}};
}

}  // namespace pumatune::cli

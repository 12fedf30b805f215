#include "client/rpc/best_gains.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/output/proto_json.h"
#include "worker/problems/proto_mapping.h"

namespace pumatune::cli {

absl::StatusOr<BestGains> BestGainsOf(int64_t job_id, const v1::GetBestResponse& best) {
  const absl::StatusOr<control::Parameterization> parameterization =
      problems::ParameterizationFromProto(best.parameterization());
  if (!parameterization.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("job ", job_id, ": parameterization: ", parameterization.status().message()));
  }
  const control::Parameterization p = *parameterization;
  const std::vector<control::Gene> genes = control::DefaultGenes(p);
  const std::string kind = control::ParameterizationName(p);
  if (best.gains_size() != static_cast<int>(genes.size())) {
    return absl::FailedPreconditionError(absl::StrCat(
        "job ", job_id, ": the best genome has ", best.gains_size(), " genes, not the ",
        genes.size(), " MRAC gains of the ", kind, " parameterization (not an MRAC tuning job?)"));
  }
  for (int g = 0; g < best.gene_names_size(); ++g) {
    if (best.gene_names(g) != genes[g].name) {
      return absl::FailedPreconditionError(absl::StrCat(
          "job ", job_id, ": gene ", g + 1, " is named '", best.gene_names(g),
          "' by the coordinator, '", genes[g].name, "' by the ", kind, " parameterization"));
    }
  }
  const absl::StatusOr<control::MracGains> gains =
      control::GainsFromGenome(p, {best.gains().data(), static_cast<size_t>(best.gains_size())});
  if (!gains.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("job ", job_id, ": best genome: ", gains.status().message()));
  }
  nlohmann::ordered_json annotations = {
      {"comment", absl::StrCat("Best gains of pumatune job ", job_id)},
      {"job", job_id},
      {"fitness", best.best().fitness()},
      {"generation", best.best().generation()},
      {"island", best.best().island()}};
  if (best.has_adaptation()) annotations["adaptation"] = ProtoToJson(best.adaptation());
  if (best.has_verification()) {
    const v1::Verification& v = best.verification();
    annotations["verification"] = {{"fitness_verify", v.fitness_verify()},
                                   {"rel_diff", v.rel_diff()},
                                   {"verified", v.verified()}};
  }
  return BestGains{*gains, std::move(annotations)};
}

}  // namespace pumatune::cli

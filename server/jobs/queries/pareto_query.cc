// JobQueries::ParetoFront: the non-dominated set of a stored generation of an NSGA-II job, by
// the objective vectors ObjectivesFromSpec computes from each individual's diagnostics.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <vector>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/ga/nsga2/front.h"
#include "server/ga/nsga2/nsga2_island.h"
#include "server/ga/nsga2/sorting.h"
#include "server/ga/population/ids.h"
#include "server/jobs/queries/job_queries.h"
#include "server/jobs/spec/job_spec.h"

namespace pumatune::server {
namespace {

absl::Status CheckWeights(const google::protobuf::RepeatedField<double>& weights, int count) {
  if (weights.empty()) return absl::OkStatus();
  if (weights.size() != count) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "pick_weights: one weight per objective (%d) or none, got %d", count, weights.size()));
  }
  double sum = 0;
  for (int j = 0; j < weights.size(); ++j) {
    if (!std::isfinite(weights[j]) || weights[j] < 0) {
      return absl::InvalidArgumentError(
          absl::StrFormat("pick_weights[%d]: must be finite and >= 0, got %g", j, weights[j]));
    }
    sum += weights[j];
  }
  if (sum <= 0) return absl::InvalidArgumentError("pick_weights: must not all be 0");
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<v1::GetParetoFrontResponse> JobQueries::ParetoFront(
    const v1::GetParetoFrontRequest& request) {
  absl::StatusOr<v1::Job> job = store_->GetJob(request.job_id());
  if (!job.ok()) return job.status();
  absl::StatusOr<std::shared_ptr<const CompiledJob>> compiled = compiled_.Get(request.job_id());
  if (!compiled.ok()) return compiled.status();
  if (!(*compiled)->options.multi_objective_islands()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "job_id: job ", job->id(), " is not multi-objective (its islands are not nsga2)"));
  }
  const ga::MultiObjective& mo = (*compiled)->options.multi_objective;
  const int m = mo.count;
  if (absl::Status s = CheckWeights(request.pick_weights(), m); !s.ok()) return s;

  int generation = 0;
  if (request.has_generation()) {
    generation = static_cast<int>(request.generation());
  } else {
    absl::StatusOr<std::optional<int>> last =
        store_->generations().LastCommittedGeneration(job->id());
    if (!last.ok()) return last.status();
    if (!last->has_value()) {
      return absl::FailedPreconditionError(
          absl::StrCat("job ", job->id(), " has no committed generation yet"));
    }
    generation = **last;
  }
  absl::StatusOr<store::StoredGeneration> stored =
      store_->generations().LoadGeneration(job->id(), generation);
  if (!stored.ok()) return stored.status();

  // Each individual once (a migrant is stored on both islands), then its objectives.
  std::vector<const v1::Individual*> individuals;
  absl::flat_hash_set<uint64_t> seen;
  for (const v1::Individual& ind : stored->individuals) {
    if (seen.insert(ind.id()).second) individuals.push_back(&ind);
  }
  const int k = static_cast<int>(individuals.size());
  if (k == 0) {
    return absl::DataLossError(
        absl::StrFormat("job %d generation %d has no stored individuals", job->id(), generation));
  }
  std::vector<double> f(static_cast<size_t>(k) * m), violation(k);
  for (int i = 0; i < k; ++i) {
    ga::ObjectiveVector(mo, individuals[i]->diagnostics(),
                        absl::MakeSpan(f).subspan(static_cast<size_t>(i) * m, m), violation[i]);
  }
  std::vector<int> front = ga::NonDominatedSort(f, m, violation).fronts.at(0);
  std::sort(front.begin(), front.end(), [&](int a, int b) {
    for (int j = 0; j < m; ++j) {
      if (f[a * m + j] != f[b * m + j]) return f[a * m + j] < f[b * m + j];
    }
    return individuals[a]->id() < individuals[b]->id();
  });

  v1::GetParetoFrontResponse response;
  response.set_generation(generation);
  for (const std::string& name : job->spec().ga().objectives()) response.add_objective_names(name);
  const ga::Problem& problem = (*compiled)->problem;
  for (const ga::Gene& gene : problem.genes()) response.add_gene_names(gene.name);
  std::vector<double> front_f;
  for (int i : front) {
    v1::ParetoPoint& point = *response.add_points();
    *point.mutable_individual() = *individuals[i];
    point.mutable_individual()->clear_diagnostics();  // GetIndividuals has them.
    const absl::Span<const double> fi =
        absl::MakeConstSpan(f).subspan(static_cast<size_t>(i) * m, m);
    point.mutable_objectives()->Add(fi.begin(), fi.end());
    front_f.insert(front_f.end(), fi.begin(), fi.end());
    point.set_violation(violation[i]);
    point.set_born(ga::ParseId(point.individual().id()).generation);
    point.mutable_gains()->Resize(problem.n_genes(), 0.0);
    problem.DecodeRows(point.individual().genome(),
                       absl::MakeSpan(point.mutable_gains()->mutable_data(), problem.n_genes()));
  }
  response.set_picked(request.pick_weights().empty()
                          ? ga::KneePoint(front_f, m)
                          : ga::WeightedPick(front_f, request.pick_weights()));
  if (job->spec().has_mrac()) {
    *response.mutable_adaptation() = job->spec().mrac().adaptation();
    response.set_parameterization(job->spec().mrac().parameterization());
  }
  if (response.ByteSizeLong() > kMaxReplyBytes) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "the front of generation %d has %d points, more than one reply holds; read the "
        "population with GetIndividuals per island",
        generation, front.size()));
  }
  return response;
}

}  // namespace pumatune::server

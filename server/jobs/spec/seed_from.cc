#include "server/jobs/spec/seed_from.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "pumatune/v1/job_states.h"
#include "server/jobs/spec/spec_errors.h"

namespace pumatune::server {
namespace {

constexpr char kJobField[] = "seed_from.job_id";

// "an MRAC tuning", "a benchmark" or "a path planning", as in "job 3 is a benchmark job".
std::string KindOf(const CompiledJob& job) {
  if (job.path.has_value()) return "a path planning";
  return job.worker_problem.has_mrac() ? "an MRAC tuning" : "a benchmark";
}

// "35 genes Kp1..mu"; a problem has at least one gene.
std::string GeneRange(const std::vector<ga::Gene>& genes) {
  return absl::StrCat(genes.size(), genes.size() == 1 ? " gene " : " genes ", genes.front().name,
                      "..", genes.back().name);
}

// The same gene names in the same order, or which is the first to differ.
absl::Status CheckSameGenes(int64_t source_id, const ga::Problem& source, const ga::Problem& job) {
  const std::vector<ga::Gene>& there = source.genes();
  const std::vector<ga::Gene>& here = job.genes();
  size_t i = 0;
  while (i < there.size() && i < here.size() && there[i].name == here[i].name) ++i;
  if (i == there.size() && i == here.size()) return absl::OkStatus();
  const std::string differs =
      i == here.size() ? absl::StrFormat("gene %d, %s, is not tuned here", i + 1, there[i].name)
      : i == there.size()
          ? absl::StrFormat("gene %d, %s, is not tuned there", i + 1, here[i].name)
          : absl::StrFormat("gene %d is %s there, %s here", i + 1, there[i].name, here[i].name);
  return Invalid("seed_from", absl::StrFormat("job %d tunes %s, this job %s: %s", source_id,
                                              GeneRange(there), GeneRange(here), differs));
}

}  // namespace

absl::StatusOr<std::vector<double>> SeedPopulation(store::JobStore& store, CompiledJobs& jobs,
                                                   const CompiledJob& job,
                                                   const v1::SeedFrom& seed_from) {
  if (job.path.has_value()) {
    return Invalid("seed_from",
                   "a path planning job seeds each point's GA itself; only MRAC tuning and "
                   "benchmark jobs take a seed_from");
  }
  if (!v1::SeedKind_IsValid(seed_from.kind())) {
    return Invalid("seed_from.kind", absl::StrCat("unknown value ", seed_from.kind()));
  }
  const int64_t id = seed_from.job_id();
  absl::StatusOr<v1::Job> source = store.GetJob(id);
  if (absl::IsNotFound(source.status())) return Invalid(kJobField, source.status().message());
  if (!source.ok()) return source.status();
  absl::StatusOr<std::shared_ptr<const CompiledJob>> source_job = jobs.Get(id);
  if (absl::IsInvalidArgument(source_job.status())) {
    return Invalid(kJobField, absl::StrCat("job ", id, "'s spec: ", source_job.status().message()));
  }
  if (!source_job.ok()) return source_job.status();
  const CompiledJob* compiled = source_job->get();
  if (compiled->path.has_value() ||
      compiled->worker_problem.has_mrac() != job.worker_problem.has_mrac()) {
    return Invalid(kJobField, absl::StrCat("job ", id, " is ", KindOf(*compiled), " job, this job ",
                                           KindOf(job), " job"));
  }
  if (!v1::IsFinal(source->state())) {
    return Invalid(
        kJobField,
        absl::StrCat("job ", id, " is ",
                     absl::StripPrefix(v1::JobState_Name(source->state()), "JOB_STATE_"),
                     ", and its population may still change; seed from a SUCCEEDED, FAILED or "
                     "CANCELLED job"));
  }
  absl::StatusOr<std::optional<int>> last = store.generations().LastCommittedGeneration(id);
  if (!last.ok()) return last.status();
  if (!last->has_value()) {
    return Invalid(kJobField, absl::StrCat("job ", id, " has no committed generation"));
  }
  if (absl::Status s = CheckSameGenes(id, compiled->problem, job.problem); !s.ok()) return s;
  absl::StatusOr<store::StoredGeneration> final_population =
      store.generations().LoadGeneration(id, **last);
  if (!final_population.ok()) return final_population.status();

  // The store gives them by island, then slot: a stable sort keeps that order among equal ones.
  std::vector<const v1::Individual*> order;
  for (const v1::Individual& individual : final_population->individuals) {
    order.push_back(&individual);
  }
  if (seed_from.kind() == v1::SEED_KIND_BEST) {
    std::stable_sort(order.begin(), order.end(),
                     [](const v1::Individual* a, const v1::Individual* b) {
                       return a->fitness() < b->fitness();
                     });
  }
  size_t rows = std::min(order.size(), static_cast<size_t>(job.options.islands) *
                                           static_cast<size_t>(job.options.population_size));
  if (seed_from.count() > 0) rows = std::min<size_t>(rows, seed_from.count());

  const int n = job.problem.n_genes();
  std::vector<double> population;
  population.reserve(rows * n);
  for (size_t r = 0; r < rows; ++r) {
    const v1::Individual& individual = *order[r];
    if (individual.genome_size() != n) {
      return absl::DataLossError(
          absl::StrFormat("job %d's individual %d has %d genes, its problem %d", id,
                          individual.id(), individual.genome_size(), n));
    }
    for (int j = 0; j < n; ++j) {
      const ga::Gene& gene = job.problem.genes()[j];
      population.push_back(
          std::clamp(compiled->problem.Decode(j, individual.genome(j)), gene.lo, gene.hi));
    }
  }
  return population;
}

}  // namespace pumatune::server

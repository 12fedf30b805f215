#include "tests/integration/job_result.h"

#include <gtest/gtest.h>

#include <string>

#include "absl/strings/str_cat.h"

namespace pumatune::integration {
namespace {

// What may differ between two runs of the same spec.
v1::GenerationRecord Normalized(v1::GenerationRecord record) {
  record.clear_job_id();
  for (v1::IslandStats& island : *record.mutable_islands()) island.clear_wall_time_s();
  return record;
}

// Text format prints doubles with round-trip precision, so equal text is equal bits (NaNs aside,
// which the GA never stores).
bool SameText(const google::protobuf::Message& expected, const google::protobuf::Message& actual,
              const std::string& what) {
  const std::string e = expected.DebugString(), a = actual.DebugString();
  EXPECT_EQ(e, a) << what;
  return e == a;
}

// The job's state, last generation and best, without its id, times and reason.
v1::Job Outcome(const v1::Job& job) {
  v1::Job outcome;
  outcome.set_state(job.state());
  if (job.has_generation()) outcome.set_generation(job.generation());
  outcome.set_best_fitness(job.best_fitness());
  *outcome.mutable_best_genome() = job.best_genome();
  return outcome;
}

}  // namespace

absl::StatusOr<JobResult> FetchResult(CoordinatorClient& client, int64_t job_id) {
  JobResult result;
  absl::StatusOr<v1::Job> job = client.GetJob(job_id);
  if (!job.ok()) return job.status();
  result.job = *std::move(job);
  absl::StatusOr<v1::GetGenerationsResponse> generations = client.GetGenerations(job_id);
  if (!generations.ok()) return generations.status();
  result.generations = *std::move(generations);
  absl::StatusOr<v1::GetIndividualsResponse> individuals = client.GetIndividuals(job_id);
  if (!individuals.ok()) return individuals.status();
  result.last_individuals = *std::move(individuals);
  absl::StatusOr<v1::GetBestResponse> best = client.GetBest(job_id);
  if (!best.ok()) return best.status();
  result.best = *std::move(best);
  return result;
}

void ExpectSameResult(const JobResult& expected, const JobResult& actual) {
  SameText(Outcome(expected.job), Outcome(actual.job), "the jobs");
  ASSERT_EQ(expected.generations.generations_size(), actual.generations.generations_size());
  // The first difference only: the rest follows from it.
  for (int g = 0; g < expected.generations.generations_size(); ++g) {
    if (!SameText(Normalized(expected.generations.generations(g)),
                  Normalized(actual.generations.generations(g)), absl::StrCat("generation ", g))) {
      break;
    }
  }
  ASSERT_EQ(expected.last_individuals.individuals_size(),
            actual.last_individuals.individuals_size());
  for (int i = 0; i < expected.last_individuals.individuals_size(); ++i) {
    if (!SameText(expected.last_individuals.individuals(i), actual.last_individuals.individuals(i),
                  absl::StrCat("individual ", i, " of the last generation"))) {
      break;
    }
  }
  SameText(expected.best, actual.best, "the best");
}

}  // namespace pumatune::integration

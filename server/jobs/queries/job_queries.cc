#include "server/jobs/queries/job_queries.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "server/jobs/queries/island_search.h"
#include "server/jobs/spec/job_spec.h"
#include "worker/control/gains.h"
#include "worker/problems/tuning_from_proto.h"
#include "worker/sim/simulator.h"
#include "worker/sim/trace.h"

namespace pumatune::server {
namespace {

constexpr uint32_t kMaxPageSize = 1000;     // ListJobs
constexpr size_t kMaxHistoryPoints = 1000;  // GetPath: points whose GA history one reply holds

// Moves items[first..] into `reply` while the reply stays within kMaxReplyBytes (at least one
// item, so that paging always advances); returns the index of the first item left, or nullopt
// when none is left.
template <typename T>
std::optional<uint32_t> FillReply(std::vector<T>& items, size_t first,
                                  google::protobuf::RepeatedPtrField<T>* reply) {
  size_t bytes = 0;
  for (size_t i = first; i < items.size(); ++i) {
    bytes += items[i].ByteSizeLong();
    if (bytes > kMaxReplyBytes && i > first) return static_cast<uint32_t>(i);
    *reply->Add() = std::move(items[i]);
  }
  return std::nullopt;
}

// A job too large for one reply (stored before specs were limited to kMaxSpecBytes): what of it
// fits, with Job.damage saying why the rest is missing.
void FitReply(v1::Job& job) {
  const size_t bytes = job.ByteSizeLong();
  if (bytes <= kMaxReplyBytes) return;
  job.clear_spec();
  job.set_reason(job.reason().substr(0, kMaxReasonLength));
  job.set_damage(absl::StrCat("job ", job.id(), " takes ", bytes,
                              " bytes, more than one reply holds (", kMaxReplyBytes,
                              "): its spec is left out"));
}

// The bytes of one TraceRow and one SolverStep in a reply (packed doubles, tags, lengths).
constexpr size_t kTraceRowBytes = sim::kTraceColumns * sizeof(double) + 6;
constexpr size_t kSolverStepBytes = 3 * (sizeof(double) + 1) + 2 + 2;
constexpr size_t kMaxTraceRows = kMaxReplyBytes / kTraceRowBytes;

// Keeps every stride-th sample of a re-simulation (sim::SampledRows), and its solver's steps when
// asked, within one reply: the rows take their share first, the steps get what is left.
class RowCollector final : public sim::SampledRows {
 public:
  RowCollector(uint32_t stride, bool steps, size_t rows, v1::TraceGenomeResponse* response)
      : SampledRows(stride, kMaxTraceRows),
        steps_(steps),
        max_steps_((kMaxReplyBytes - std::min(rows, kMaxTraceRows) * kTraceRowBytes) /
                   kSolverStepBytes),
        response_(response) {
    response_->set_stride(stride);
  }
  void RecordStep(const sim::SolverStep& step) override {
    if (!steps_) return;
    if (response_->steps_size() >= static_cast<int>(max_steps_)) {
      response_->set_steps_truncated(true);
      return;
    }
    v1::SolverStep& out = *response_->add_steps();
    out.set_t_s(step.t);
    out.set_h_s(step.h);
    out.set_error(step.error);
    out.set_accepted(step.accepted);
  }

 private:
  void Append(const std::array<double, sim::kTraceColumns>& values) override {
    response_->add_rows()->mutable_values()->Add(values.begin(), values.end());
  }

  const bool steps_;
  const size_t max_steps_;
  v1::TraceGenomeResponse* response_;
};

}  // namespace

absl::StatusOr<v1::Job> JobQueries::Job(int64_t job_id) {
  absl::StatusOr<v1::Job> job = StoredJob(job_id);
  if (!job.ok()) return job.status();
  FitReply(*job);
  return job;
}

absl::StatusOr<v1::Job> JobQueries::StoredJob(int64_t job_id) { return store_->GetJob(job_id); }

absl::StatusOr<v1::ListJobsResponse> JobQueries::ListJobs(const v1::ListJobsRequest& request) {
  if (request.page_size() > kMaxPageSize) {
    return absl::InvalidArgumentError(
        absl::StrCat("page_size: must be at most ", kMaxPageSize, ", got ", request.page_size()));
  }
  if (!v1::JobState_IsValid(request.state())) {
    return absl::InvalidArgumentError(absl::StrCat("state: unknown value ", request.state()));
  }
  store::JobFilter filter{request.state(), request.name()};
  store::PageRequest page{static_cast<int>(request.page_size()), request.page_token()};
  absl::StatusOr<store::JobPage> result = store_->ListJobs(filter, page);
  if (!result.ok()) return result.status();
  // A page also ends before the reply outgrows what a client accepts by default; the next page
  // starts after the last job sent (the store's token is that job's id).
  for (v1::Job& job : result->jobs) FitReply(job);
  v1::ListJobsResponse response;
  response.set_next_page_token(result->next_page_token);
  if (FillReply(result->jobs, 0, response.mutable_jobs())) {
    response.set_next_page_token(absl::StrCat(response.jobs(response.jobs_size() - 1).id()));
  }
  return response;
}

absl::StatusOr<v1::GetGenerationsResponse> JobQueries::Generations(
    const v1::GetGenerationsRequest& request) {
  absl::StatusOr<std::vector<v1::GenerationRecord>> records =
      store_->generations().GetGenerations(request.job_id());
  if (!records.ok()) return records.status();
  absl::StatusOr<std::shared_ptr<const CompiledJob>> compiled = compiled_.Get(request.job_id());
  if (!compiled.ok()) return compiled.status();
  for (v1::GenerationRecord& record : *records) {
    FillIslandSearch((*compiled)->options, (*compiled)->problem.n_genes(), record);
  }
  v1::GetGenerationsResponse response;
  if (std::optional<uint32_t> next =
          FillReply(*records, request.from_generation(), response.mutable_generations())) {
    response.set_next_generation(*next);
  }
  return response;
}

absl::StatusOr<v1::GetIndividualsResponse> JobQueries::Individuals(
    const v1::GetIndividualsRequest& request) {
  v1::GetIndividualsResponse response;
  int generation = 0;
  if (request.has_generation()) {
    generation = static_cast<int>(request.generation());
  } else {
    absl::StatusOr<std::optional<int>> last =
        store_->generations().LastCommittedGeneration(request.job_id());
    if (!last.ok()) return last.status();
    if (!last->has_value()) return response;
    generation = **last;
  }
  absl::StatusOr<store::StoredGeneration> stored =
      store_->generations().LoadGeneration(request.job_id(), generation);
  if (!stored.ok()) return stored.status();
  std::vector<v1::Individual> selected;
  for (v1::Individual& ind : stored->individuals) {
    if (request.has_island() && ind.island() != request.island()) continue;
    selected.push_back(std::move(ind));
  }
  if (std::optional<uint32_t> next =
          FillReply(selected, request.from_index(), response.mutable_individuals())) {
    response.set_next_index(*next);
  }
  return response;
}

absl::StatusOr<v1::GetPathResponse> JobQueries::Path(const v1::GetPathRequest& request) {
  absl::StatusOr<v1::Job> job = store_->GetJob(request.job_id());
  if (!job.ok()) return job.status();
  if (!job->spec().has_path()) {
    return absl::InvalidArgumentError(
        absl::StrCat("job_id: job ", job->id(), " is not a path job"));
  }
  const uint32_t n = job->path().points();
  if (request.history_points_size() > static_cast<int>(kMaxHistoryPoints)) {
    return absl::InvalidArgumentError(absl::StrCat("history_points: at most ", kMaxHistoryPoints,
                                                   ", got ", request.history_points_size()));
  }
  for (int i = 0; i < request.history_points_size(); ++i) {
    const uint32_t k = request.history_points(i);
    if (k < 1 || k > n) {
      return absl::InvalidArgumentError(
          absl::StrCat("history_points[", i, "]: points are 1..", n, ", got ", k));
    }
  }
  store::PathStore& paths = store_->paths();
  absl::StatusOr<std::vector<v1::Waypoint>> waypoints = paths.GetWaypoints(job->id());
  if (!waypoints.ok()) return waypoints.status();
  absl::StatusOr<std::vector<v1::PathPointGeneration>> history = paths.GetPointHistory(
      job->id(),
      std::vector<uint32_t>(request.history_points().begin(), request.history_points().end()));
  if (!history.ok()) return history.status();
  absl::StatusOr<std::vector<v1::TrackedSample>> track = paths.GetTrack(job->id());
  if (!track.ok()) return track.status();
  v1::GetPathResponse response;
  *response.mutable_summary() = job->path();
  for (v1::Waypoint& w : *waypoints) {
    if (w.index() == 0) {
      *response.mutable_start() = std::move(w);
    } else {
      *response.add_waypoints() = std::move(w);
    }
  }
  for (v1::PathPointGeneration& g : *history) *response.add_history() = std::move(g);
  for (v1::TrackedSample& t : *track) *response.add_track() = std::move(t);
  return response;
}

absl::StatusOr<v1::GetBestResponse> JobQueries::Best(int64_t job_id) {
  absl::StatusOr<v1::Job> job = store_->GetJob(job_id);
  if (!job.ok()) return job.status();
  if (job->spec().has_path()) {
    return absl::InvalidArgumentError(
        absl::StrCat("job_id: job ", job->id(),
                     " is a path job, which has waypoints (GetPath), not a best genome"));
  }
  absl::StatusOr<std::optional<v1::Individual>> best = store_->generations().BestIndividual(job_id);
  if (!best.ok()) return best.status();
  if (!best->has_value()) {
    return absl::FailedPreconditionError(
        absl::StrCat("job ", job_id, " has no committed generation yet"));
  }
  absl::StatusOr<std::shared_ptr<const CompiledJob>> compiled = compiled_.Get(job_id);
  if (!compiled.ok()) return compiled.status();
  v1::GetBestResponse response;
  *response.mutable_best() = **best;
  const ga::Problem& problem = (*compiled)->problem;
  response.mutable_gains()->Resize(problem.n_genes(), 0.0);
  problem.DecodeRows(response.best().genome(),
                     absl::MakeSpan(response.mutable_gains()->mutable_data(), problem.n_genes()));
  for (const ga::Gene& gene : problem.genes()) response.add_gene_names(gene.name);
  if (job->has_verification()) *response.mutable_verification() = job->verification();
  if (job->spec().has_mrac()) {
    *response.mutable_adaptation() = job->spec().mrac().adaptation();
    response.set_parameterization(job->spec().mrac().parameterization());
  }
  return response;
}

absl::StatusOr<v1::TraceGenomeResponse> JobQueries::Trace(const v1::TraceGenomeRequest& request) {
  absl::StatusOr<v1::Job> job = store_->GetJob(request.job_id());
  if (!job.ok()) return job.status();
  if (!job->spec().has_mrac()) {
    return absl::InvalidArgumentError("job_id: TraceGenome needs an MRAC tuning job");
  }
  absl::StatusOr<std::shared_ptr<const CompiledJob>> compiled = compiled_.Get(request.job_id());
  if (!compiled.ok()) return compiled.status();
  const problems::Tuning* mrac = (*compiled)->mrac.get();
  std::vector<double> genome(request.genome().begin(), request.genome().end());
  if (genome.empty()) {
    absl::StatusOr<v1::GetBestResponse> best = Best(request.job_id());
    if (!best.ok()) return best.status();
    genome.assign(best->gains().begin(), best->gains().end());
  }
  absl::StatusOr<control::MracGains> gains =
      control::GainsFromGenome(mrac->problem.parameterization, genome);
  if (!gains.ok()) return absl::InvalidArgumentError(gains.status().message());
  const std::vector<sim::WeightedScenario>& scenarios = mrac->problem.scenarios;
  size_t k = 0;
  if (!request.scenario().empty()) {
    while (k < scenarios.size() && scenarios[k].scenario.name != request.scenario()) ++k;
    if (k == scenarios.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat("scenario: the job has no scenario '", request.scenario(), "'"));
    }
  }
  v1::TraceGenomeResponse response;
  for (absl::string_view column : absl::StrSplit(sim::CsvTraceWriter::Header(), ',')) {
    response.add_columns(std::string(column));
  }
  const sim::Scenario& scenario = scenarios[k].scenario;
  const double samples = std::ceil(scenario.duration / scenario.dt - 1e-9) + 1;
  const uint32_t fit = static_cast<uint32_t>(std::ceil(samples / kMaxTraceRows));
  const uint32_t stride = std::max({request.stride(), 1u, fit});
  RowCollector rows(stride, request.solver_steps(),
                    static_cast<size_t>(std::ceil(samples / stride)), &response);
  absl::StatusOr<sim::SimResult> result =
      sim::Simulate(mrac->plants[0], scenario, *gains, mrac->problem.options, &rows);
  if (!result.ok()) return result.status();
  response.set_fitness(result->J);
  return response;
}

absl::StatusOr<v1::Validation> JobQueries::Validation(int64_t job_id) {
  absl::StatusOr<std::optional<v1::Validation>> validation =
      store_->results().GetValidation(job_id);
  if (!validation.ok()) return validation.status();
  if (!validation->has_value()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "job ", job_id, " has no validation: only a succeeded MRAC tuning job has one"));
  }
  return **std::move(validation);
}

}  // namespace pumatune::server

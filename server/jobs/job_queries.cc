#include "server/jobs/job_queries.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "server/jobs/job_spec.h"
#include "worker/control/gains.h"
#include "worker/problems/mrac_problem.h"
#include "worker/problems/proto_mapping.h"
#include "worker/sim/simulator.h"
#include "worker/sim/trace.h"

namespace pumatune::server {
namespace {

// The bytes of one TraceRow and one SolverStep in a reply (packed doubles, tags, lengths).
constexpr size_t kTraceRowBytes = sim::kTraceColumns * sizeof(double) + 6;
constexpr size_t kSolverStepBytes = 3 * (sizeof(double) + 1) + 2 + 2;
constexpr size_t kMaxTraceRows = kMaxReplyBytes / kTraceRowBytes;

// Keeps every stride-th sample of a re-simulation, and its solver's steps when asked, within
// one reply: the rows take their share first, the steps get what is left.
class RowCollector final : public sim::TraceSink {
 public:
  RowCollector(uint32_t stride, bool steps, size_t rows, v1::TraceGenomeResponse* response)
      : stride_(stride),
        steps_(steps),
        max_steps_((kMaxReplyBytes - std::min(rows, kMaxTraceRows) * kTraceRowBytes) /
                   kSolverStepBytes),
        response_(response) {
    response_->set_stride(stride);
  }
  void Record(const sim::TraceRow& row) override {
    if (count_++ % stride_ != 0 || response_->rows_size() >= static_cast<int>(kMaxTraceRows)) {
      return;
    }
    const std::array<double, sim::kTraceColumns> values = sim::TraceValues(row);
    response_->add_rows()->mutable_values()->Add(values.begin(), values.end());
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
  const uint32_t stride_;
  const bool steps_;
  const size_t max_steps_;
  uint64_t count_ = 0;
  v1::TraceGenomeResponse* response_;
};

}  // namespace

absl::StatusOr<v1::GetBestResponse> JobQueries::Best(int64_t job_id) {
  absl::StatusOr<v1::Job> job = store_->GetJob(job_id);
  if (!job.ok()) return job.status();
  if (job->spec().has_path()) {
    return absl::InvalidArgumentError(
        absl::StrCat("job_id: job ", job->id(),
                     " is a path job, which has waypoints (GetPath), not a best genome"));
  }
  absl::StatusOr<std::optional<v1::Individual>> best = store_->BestIndividual(job_id);
  if (!best.ok()) return best.status();
  if (!best->has_value()) {
    return absl::FailedPreconditionError(
        absl::StrCat("job ", job_id, " has no committed generation yet"));
  }
  absl::StatusOr<CompiledJob> compiled = CompileJob(job->spec());
  if (!compiled.ok()) return compiled.status();
  v1::GetBestResponse response;
  *response.mutable_best() = **best;
  const ga::Problem& problem = compiled->problem;
  response.mutable_gains()->Resize(problem.n_genes(), 0.0);
  problem.DecodeRows(response.best().genome(),
                     absl::MakeSpan(response.mutable_gains()->mutable_data(), problem.n_genes()));
  for (const ga::Gene& gene : problem.genes()) response.add_gene_names(gene.name);
  if (job->has_verification()) *response.mutable_verification() = job->verification();
  if (job->spec().has_mrac()) {
    *response.mutable_adaptation() = job->spec().mrac().adaptation();
    response.set_parameterization(problems::ParameterizationToProto(
        problems::ParameterizationFromProto(job->spec().mrac().parameterization())
            .value_or(control::Parameterization::kDiagonal)));
  }
  return response;
}

absl::StatusOr<v1::TraceGenomeResponse> JobQueries::Trace(const v1::TraceGenomeRequest& request) {
  absl::StatusOr<v1::Job> job = store_->GetJob(request.job_id());
  if (!job.ok()) return job.status();
  if (!job->spec().has_mrac()) {
    return absl::InvalidArgumentError("job_id: TraceGenome needs an MRAC tuning job");
  }
  absl::StatusOr<problems::MracProblem> mrac = problems::MracProblemFromProto(job->spec().mrac());
  if (!mrac.ok()) return mrac.status();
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
  absl::StatusOr<std::optional<v1::Validation>> validation = store_->GetValidation(job_id);
  if (!validation.ok()) return validation.status();
  if (!validation->has_value()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "job ", job_id, " has no validation: only a succeeded MRAC tuning job has one"));
  }
  return **std::move(validation);
}

}  // namespace pumatune::server

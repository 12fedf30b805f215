#include "tests/integration/coordinator_client.h"

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace pumatune::integration {

absl::Status ToAbsl(const grpc::Status& status) {
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

CoordinatorClient::CoordinatorClient(const std::string& address, std::string token)
    : token_(std::move(token)),
      channel_(grpc::CreateChannel(address, grpc::InsecureChannelCredentials())),
      stub_(v1::Coordinator::NewStub(channel_)) {}

std::unique_ptr<grpc::ClientContext> CoordinatorClient::Context(absl::Duration timeout,
                                                                bool wait_for_ready) const {
  auto context = std::make_unique<grpc::ClientContext>();
  if (!token_.empty()) context->AddMetadata("authorization", "Bearer " + token_);
  context->set_deadline(absl::ToChronoTime(absl::Now() + timeout));
  context->set_wait_for_ready(wait_for_ready);
  return context;
}

absl::StatusOr<v1::Job> CoordinatorClient::Submit(const v1::JobSpec& spec,
                                                  const std::string& request_id) {
  v1::SubmitJobRequest request;
  request.set_request_id(request_id);
  *request.mutable_spec() = spec;
  v1::Job job;
  grpc::Status status = stub_->SubmitJob(Context().get(), request, &job);
  if (!status.ok()) return ToAbsl(status);
  return job;
}

absl::StatusOr<v1::Job> CoordinatorClient::GetJob(int64_t job_id) {
  v1::GetJobRequest request;
  request.set_job_id(job_id);
  v1::Job job;
  grpc::Status status = stub_->GetJob(Context().get(), request, &job);
  if (!status.ok()) return ToAbsl(status);
  return job;
}

absl::StatusOr<v1::Job> CoordinatorClient::Cancel(int64_t job_id, const std::string& reason) {
  v1::CancelJobRequest request;
  request.set_job_id(job_id);
  request.set_reason(reason);
  v1::Job job;
  grpc::Status status = stub_->CancelJob(Context().get(), request, &job);
  if (!status.ok()) return ToAbsl(status);
  return job;
}

absl::StatusOr<v1::GetGenerationsResponse> CoordinatorClient::GetGenerations(int64_t job_id) {
  v1::GetGenerationsRequest request;
  request.set_job_id(job_id);
  v1::GetGenerationsResponse all;
  while (true) {
    v1::GetGenerationsResponse page;
    grpc::Status status = stub_->GetGenerations(Context().get(), request, &page);
    if (!status.ok()) return ToAbsl(status);
    all.mutable_generations()->MergeFrom(page.generations());
    if (!page.has_next_generation()) return all;
    request.set_from_generation(page.next_generation());
  }
}

absl::StatusOr<v1::GetIndividualsResponse> CoordinatorClient::GetIndividuals(
    int64_t job_id, std::optional<uint32_t> generation) {
  v1::GetIndividualsRequest request;
  request.set_job_id(job_id);
  if (generation) request.set_generation(*generation);
  v1::GetIndividualsResponse all;
  while (true) {
    v1::GetIndividualsResponse page;
    grpc::Status status = stub_->GetIndividuals(Context().get(), request, &page);
    if (!status.ok()) return ToAbsl(status);
    all.mutable_individuals()->MergeFrom(page.individuals());
    if (!page.has_next_index()) return all;
    request.set_from_index(page.next_index());
  }
}

absl::StatusOr<v1::GetBestResponse> CoordinatorClient::GetBest(int64_t job_id) {
  v1::GetBestRequest request;
  request.set_job_id(job_id);
  v1::GetBestResponse response;
  grpc::Status status = stub_->GetBest(Context().get(), request, &response);
  if (!status.ok()) return ToAbsl(status);
  return response;
}

absl::StatusOr<v1::GetParetoFrontResponse> CoordinatorClient::GetParetoFront(
    const v1::GetParetoFrontRequest& request) {
  v1::GetParetoFrontResponse response;
  grpc::Status status = stub_->GetParetoFront(Context().get(), request, &response);
  if (!status.ok()) return ToAbsl(status);
  return response;
}

absl::StatusOr<std::vector<v1::Job>> CoordinatorClient::ListAllJobs() {
  std::vector<v1::Job> jobs;
  v1::ListJobsRequest request;
  request.set_page_size(1000);
  do {
    v1::ListJobsResponse response;
    grpc::Status status = stub_->ListJobs(Context().get(), request, &response);
    if (!status.ok()) return ToAbsl(status);
    jobs.insert(jobs.end(), response.jobs().begin(), response.jobs().end());
    request.set_page_token(response.next_page_token());
  } while (!request.page_token().empty());
  return jobs;
}

absl::StatusOr<JobProgress> CoordinatorClient::Watch(
    int64_t job_id, absl::Duration timeout, const std::function<bool(const JobProgress&)>& done) {
  const absl::Time end = absl::Now() + timeout;
  JobProgress progress;
  while (true) {
    std::unique_ptr<grpc::ClientContext> context = Context(end - absl::Now(), true);
    v1::WatchJobRequest request;
    request.set_job_id(job_id);
    std::unique_ptr<grpc::ClientReader<v1::WatchJobResponse>> reader =
        stub_->WatchJob(context.get(), request);
    v1::WatchJobResponse response;
    while (reader->Read(&response)) {
      if (response.has_snapshot()) {
        progress.state = response.snapshot().state();
        progress.generation.reset();
        if (response.snapshot().has_generation()) {
          progress.generation = response.snapshot().generation();
        }
      } else if (response.event().kind() == v1::JOB_EVENT_KIND_STATE) {
        progress.state = response.event().state();
      } else if (response.event().kind() == v1::JOB_EVENT_KIND_GENERATION) {
        progress.generation = response.event().generation().generation();
      }
      if (done(progress)) {
        context->TryCancel();
        reader->Finish().IgnoreError();
        return progress;
      }
    }
    const grpc::Status status = reader->Finish();
    if (status.ok() && IsFinal(progress.state)) {
      return absl::FailedPreconditionError(
          absl::StrCat("job ", job_id, " ended in ", v1::JobState_Name(progress.state),
                       " at generation ", progress.generation ? *progress.generation : -1));
    }
    // A stream that ended early (a shutdown) or broke (a killed coordinator): watch again.
    const bool again = status.ok() || status.error_code() == grpc::StatusCode::UNAVAILABLE;
    if (!again || absl::Now() >= end) {
      return absl::Status(status.ok() ? absl::StatusCode::kDeadlineExceeded : ToAbsl(status).code(),
                          absl::StrCat("WatchJob ", job_id, ": ", status.error_message()));
    }
    absl::SleepFor(absl::Milliseconds(50));
  }
}

absl::StatusOr<JobProgress> CoordinatorClient::WaitForGeneration(int64_t job_id,
                                                                 uint32_t generation,
                                                                 absl::Duration timeout) {
  return Watch(job_id, timeout, [generation](const JobProgress& p) {
    return p.generation && *p.generation >= generation;
  });
}

absl::StatusOr<v1::Job> CoordinatorClient::WaitForEnd(int64_t job_id, absl::Duration timeout) {
  absl::StatusOr<JobProgress> progress =
      Watch(job_id, timeout, [](const JobProgress& p) { return IsFinal(p.state); });
  if (!progress.ok()) return progress.status();
  return GetJob(job_id);
}

}  // namespace pumatune::integration

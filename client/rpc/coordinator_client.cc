#include "client/rpc/coordinator_client.h"

#include <algorithm>

namespace pumatune::cli {
namespace {

// ListJobs' largest page (coordinator.proto).
constexpr uint32_t kMaxPageSize = 1000;

// One unary call of `method` on `stub` with a fresh unary context.
template <typename Stub, typename Request, typename Response>
absl::StatusOr<Response> Unary(const Connection& connection, Stub& stub,
                               grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&,
                                                            Response*),
                               const Request& request) {
  Response response;
  const grpc::Status status = (stub.*method)(connection.UnaryContext().get(), request, &response);
  if (!status.ok()) return FromGrpc(status);
  return response;
}

}  // namespace

absl::Status FromGrpc(const grpc::Status& status) {
  // gRPC and Abseil share the canonical code numbers.
  return absl::Status(static_cast<absl::StatusCode>(static_cast<int>(status.error_code())),
                      status.error_message());
}

CoordinatorClient::CoordinatorClient(Connection connection)
    : connection_(std::move(connection)),
      coordinator_(v1::Coordinator::NewStub(connection_.channel())),
      health_(grpc::health::v1::Health::NewStub(connection_.channel())) {}

absl::StatusOr<CoordinatorClient> CoordinatorClient::Open(const ConnectionOptions& options) {
  absl::StatusOr<Connection> connection = Connection::Open(options);
  if (!connection.ok()) return connection.status();
  return CoordinatorClient(*std::move(connection));
}

absl::StatusOr<v1::Job> CoordinatorClient::Submit(const v1::JobSpec& spec,
                                                  const std::string& request_id) const {
  v1::SubmitJobRequest request;
  *request.mutable_spec() = spec;
  request.set_request_id(request_id);
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::SubmitJob, request);
}

absl::StatusOr<v1::Job> CoordinatorClient::GetJob(int64_t job_id) const {
  v1::GetJobRequest request;
  request.set_job_id(job_id);
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::GetJob, request);
}

absl::StatusOr<v1::ListJobsResponse> CoordinatorClient::ListJobs(
    const v1::ListJobsRequest& request) const {
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::ListJobs, request);
}

absl::StatusOr<std::vector<v1::Job>> CoordinatorClient::ListJobs(v1::ListJobsRequest filter,
                                                                 uint32_t limit) const {
  filter.clear_page_token();
  std::vector<v1::Job> jobs;
  do {
    const uint32_t wanted = limit == 0 ? kMaxPageSize : limit - static_cast<uint32_t>(jobs.size());
    filter.set_page_size(std::min(wanted, kMaxPageSize));
    absl::StatusOr<v1::ListJobsResponse> page = ListJobs(filter);
    if (!page.ok()) return page.status();
    for (v1::Job& job : *page->mutable_jobs()) {
      if (limit != 0 && jobs.size() == limit) break;
      jobs.push_back(std::move(job));
    }
    filter.set_page_token(page->next_page_token());
  } while (!filter.page_token().empty() && (limit == 0 || jobs.size() < limit));
  return jobs;
}

absl::StatusOr<v1::Job> CoordinatorClient::Cancel(int64_t job_id, const std::string& reason) const {
  v1::CancelJobRequest request;
  request.set_job_id(job_id);
  request.set_reason(reason);
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::CancelJob, request);
}

absl::StatusOr<v1::GetGenerationsResponse> CoordinatorClient::GetGenerationsPage(
    int64_t job_id, uint32_t from_generation) const {
  v1::GetGenerationsRequest request;
  request.set_job_id(job_id);
  request.set_from_generation(from_generation);
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::GetGenerations, request);
}

absl::StatusOr<v1::GetGenerationsResponse> CoordinatorClient::GetGenerations(int64_t job_id) const {
  v1::GetGenerationsResponse all;
  uint32_t from = 0;
  while (true) {
    absl::StatusOr<v1::GetGenerationsResponse> page = GetGenerationsPage(job_id, from);
    if (!page.ok()) return page.status();
    for (v1::GenerationRecord& record : *page->mutable_generations()) {
      *all.add_generations() = std::move(record);
    }
    if (!page->has_next_generation()) return all;
    from = page->next_generation();
  }
}

absl::StatusOr<v1::GetIndividualsResponse> CoordinatorClient::GetIndividuals(
    int64_t job_id, std::optional<uint32_t> generation) const {
  v1::GetIndividualsRequest request;
  request.set_job_id(job_id);
  if (generation) request.set_generation(*generation);
  v1::GetIndividualsResponse all;
  while (true) {
    absl::StatusOr<v1::GetIndividualsResponse> page =
        Unary(connection_, *coordinator_, &v1::Coordinator::Stub::GetIndividuals, request);
    if (!page.ok()) return page.status();
    for (v1::Individual& individual : *page->mutable_individuals()) {
      *all.add_individuals() = std::move(individual);
    }
    if (!page->has_next_index()) return all;
    request.set_from_index(page->next_index());
  }
}

absl::StatusOr<v1::GetBestResponse> CoordinatorClient::GetBest(int64_t job_id) const {
  v1::GetBestRequest request;
  request.set_job_id(job_id);
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::GetBest, request);
}

absl::StatusOr<v1::GetParetoFrontResponse> CoordinatorClient::GetParetoFront(
    const v1::GetParetoFrontRequest& request) const {
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::GetParetoFront, request);
}

absl::StatusOr<v1::Validation> CoordinatorClient::GetValidation(int64_t job_id) const {
  v1::GetValidationRequest request;
  request.set_job_id(job_id);
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::GetValidation, request);
}

absl::StatusOr<v1::GetPathResponse> CoordinatorClient::GetPath(
    const v1::GetPathRequest& request) const {
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::GetPath, request);
}

absl::StatusOr<v1::TraceGenomeResponse> CoordinatorClient::TraceGenome(
    const v1::TraceGenomeRequest& request) const {
  return Unary(connection_, *coordinator_, &v1::Coordinator::Stub::TraceGenome, request);
}

absl::StatusOr<grpc::health::v1::HealthCheckResponse> CoordinatorClient::CheckHealth(
    const std::string& service) const {
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  return Unary(connection_, *health_, &grpc::health::v1::Health::Stub::Check, request);
}

ServerStream<v1::WatchJobResponse> CoordinatorClient::WatchJob(int64_t job_id,
                                                               absl::Time deadline) const {
  std::unique_ptr<grpc::ClientContext> context = connection_.StreamContext();
  if (deadline != absl::InfiniteFuture()) context->set_deadline(absl::ToChronoTime(deadline));
  v1::WatchJobRequest request;
  request.set_job_id(job_id);
  auto reader = coordinator_->WatchJob(context.get(), request);
  return {std::move(context), std::move(reader)};
}

ServerStream<v1::BackupChunk> CoordinatorClient::Backup() const {
  std::unique_ptr<grpc::ClientContext> context = connection_.StreamContext();
  auto reader = coordinator_->Backup(context.get(), v1::BackupRequest());
  return {std::move(context), std::move(reader)};
}

}  // namespace pumatune::cli

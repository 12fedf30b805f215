// The typed client of the coordinator (proto/pumatune/v1/coordinator.proto) and of its gRPC
// health service: one method per RPC the CLI, the report and the integration tests use, each over
// a Connection (its token, TLS and, for a unary call, its deadline). The one place in client/ that
// holds a gRPC stub.
//
// A failed call's status is the call's own: the gRPC code and the server's message, unchanged,
// so that callers can tell the codes apart (retry on UNAVAILABLE, FAILED_PRECONDITION for no
// validation yet) and tests can read the server's words. What the user reads is that status
// passed through Connection::Error (client/rpc/connection.h), which the commands do, naming the
// job as they were given it.
#pragma once

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "client/rpc/connection.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "pumatune/v1/coordinator.grpc.pb.h"

namespace pumatune::cli {

// A call's gRPC status as an absl::Status with the same code and message.
absl::Status FromGrpc(const grpc::Status& status);

// A server stream being read (WatchJob, Backup): Read until it returns false, then Finish once.
template <typename Response>
class ServerStream {
 public:
  ServerStream(std::unique_ptr<grpc::ClientContext> context,
               std::unique_ptr<grpc::ClientReader<Response>> reader)
      : context_(std::move(context)), reader_(std::move(reader)) {}

  // The next message; false at the stream's end, when it broke or after Cancel.
  bool Read(Response& response) { return reader_->Read(&response); }
  // Ends the stream early; Read returns false from then on.
  void Cancel() { context_->TryCancel(); }
  // How the stream ended: OK when the server closed it, CANCELLED after Cancel, or the error.
  absl::Status Finish() { return FromGrpc(reader_->Finish()); }

 private:
  // The reader is destroyed first: it uses the context.
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientReader<Response>> reader_;
};

class CoordinatorClient {
 public:
  explicit CoordinatorClient(Connection connection);
  // Connection::Open's errors (a --tls-ca or --token-file that cannot be read).
  static absl::StatusOr<CoordinatorClient> Open(const ConnectionOptions& options);

  const Connection& connection() const { return connection_; }

  // One SubmitJob call; a retry with the same non-empty `request_id` and spec returns the job the
  // first created.
  absl::StatusOr<v1::Job> Submit(const v1::JobSpec& spec, const std::string& request_id = "") const;
  absl::StatusOr<v1::Job> GetJob(int64_t job_id) const;
  // One page of ListJobs.
  absl::StatusOr<v1::ListJobsResponse> ListJobs(const v1::ListJobsRequest& request) const;
  // The jobs `filter` selects (its state and name), newest first, following the pages, at most
  // `limit` of them (0: all); `filter`'s page size and token are ignored.
  absl::StatusOr<std::vector<v1::Job>> ListJobs(v1::ListJobsRequest filter, uint32_t limit) const;
  absl::StatusOr<std::vector<v1::Job>> ListAllJobs() const { return ListJobs({}, 0); }
  // `reason` empty: the coordinator's "cancelled by client".
  absl::StatusOr<v1::Job> Cancel(int64_t job_id, const std::string& reason = "") const;
  // One page of GetGenerations, from `from_generation`.
  absl::StatusOr<v1::GetGenerationsResponse> GetGenerationsPage(int64_t job_id,
                                                                uint32_t from_generation) const;
  // Every committed generation, the pages joined (next_generation left unset).
  absl::StatusOr<v1::GetGenerationsResponse> GetGenerations(int64_t job_id) const;
  // The individuals of `generation` (unset: the last committed one), the pages joined.
  absl::StatusOr<v1::GetIndividualsResponse> GetIndividuals(
      int64_t job_id, std::optional<uint32_t> generation = std::nullopt) const;
  absl::StatusOr<v1::GetBestResponse> GetBest(int64_t job_id) const;
  absl::StatusOr<v1::GetParetoFrontResponse> GetParetoFront(
      const v1::GetParetoFrontRequest& request) const;
  // FAILED_PRECONDITION until the job has succeeded.
  absl::StatusOr<v1::Validation> GetValidation(int64_t job_id) const;
  absl::StatusOr<v1::GetPathResponse> GetPath(const v1::GetPathRequest& request) const;
  absl::StatusOr<v1::TraceGenomeResponse> TraceGenome(const v1::TraceGenomeRequest& request) const;
  // grpc.health.v1 Health/Check of `service` (empty: the whole server).
  absl::StatusOr<grpc::health::v1::HealthCheckResponse> CheckHealth(
      const std::string& service) const;

  // The job's snapshot, then its events until it ends. Without a deadline the stream lasts as
  // long as the job; with one it ends DEADLINE_EXCEEDED then.
  ServerStream<v1::WatchJobResponse> WatchJob(int64_t job_id,
                                              absl::Time deadline = absl::InfiniteFuture()) const;
  // The coordinator's database in chunks (no deadline: its size is not known beforehand).
  ServerStream<v1::BackupChunk> Backup() const;

 private:
  Connection connection_;
  std::unique_ptr<v1::Coordinator::Stub> coordinator_;
  std::unique_ptr<grpc::health::v1::Health::Stub> health_;
};

}  // namespace pumatune::cli

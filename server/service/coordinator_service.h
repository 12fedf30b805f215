// The client-facing gRPC service (proto/pumatune/v1/coordinator.proto): a thin adapter over the
// JobManager (writes) and JobQueries (reads). Every call checks the token first. TraceGenome uses
// gRPC's callback API: its simulation runs on traces_, off the gRPC threads, and the server's
// Shutdown waits for it to finish; the service must outlive the server (coordinator.cc).
#pragma once

#include "pumatune/v1/coordinator.grpc.pb.h"
#include "server/jobs/job_manager.h"
#include "server/jobs/queries/job_queries.h"
#include "server/service/auth.h"
#include "server/service/bounded_executor.h"
#include "server/service/call_limit.h"

namespace pumatune::server {

class CoordinatorService final
    : public v1::Coordinator::WithCallbackMethod_TraceGenome<v1::Coordinator::Service> {
 public:
  // `db` is the store's file, which Backup copies.
  CoordinatorService(JobManager* jobs, TokenCheck token, std::string db)
      : jobs_(jobs), queries_(jobs->store()), token_(std::move(token)), db_(std::move(db)) {}

  grpc::Status SubmitJob(grpc::ServerContext* context, const v1::SubmitJobRequest* request,
                         v1::Job* response) override;
  grpc::Status GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request,
                      v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                        grpc::ServerWriter<v1::WatchJobResponse>* writer) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         v1::Job* response) override;
  grpc::Status GetGenerations(grpc::ServerContext* context,
                              const v1::GetGenerationsRequest* request,
                              v1::GetGenerationsResponse* response) override;
  grpc::Status GetIndividuals(grpc::ServerContext* context,
                              const v1::GetIndividualsRequest* request,
                              v1::GetIndividualsResponse* response) override;
  grpc::Status GetBest(grpc::ServerContext* context, const v1::GetBestRequest* request,
                       v1::GetBestResponse* response) override;
  grpc::Status GetValidation(grpc::ServerContext* context, const v1::GetValidationRequest* request,
                             v1::Validation* response) override;
  grpc::Status GetParetoFront(grpc::ServerContext* context,
                              const v1::GetParetoFrontRequest* request,
                              v1::GetParetoFrontResponse* response) override;
  // Finished once, from traces_ or at once when refused (token, RESOURCE_EXHAUSTED).
  grpc::ServerUnaryReactor* TraceGenome(grpc::CallbackServerContext* context,
                                        const v1::TraceGenomeRequest* request,
                                        v1::TraceGenomeResponse* response) override;
  grpc::Status GetPath(grpc::ServerContext* context, const v1::GetPathRequest* request,
                       v1::GetPathResponse* response) override;
  grpc::Status Backup(grpc::ServerContext* context, const v1::BackupRequest* request,
                      grpc::ServerWriter<v1::BackupChunk>* writer) override;

 private:
  JobManager* jobs_;
  JobQueries queries_;
  TokenCheck token_;
  const std::string db_;
  CallLimit backups_{1};  // Backup calls at once, each a copy of the file in the temp folder
  // TraceGenome calls at once, each a simulation on this machine. Last, so that its destructor,
  // which waits for the simulations running, comes before that of what they use.
  BoundedExecutor traces_{2};
};

}  // namespace pumatune::server

#include "server/service/coordinator_service.h"

#include <optional>

#include "absl/strings/str_cat.h"
#include "pumatune/v1/job_states.h"
#include "server/jobs/spec/job_spec.h"
#include "server/jobs/spec/printable_text.h"
#include "server/service/status.h"

namespace pumatune::server {

grpc::Status CoordinatorService::SubmitJob(grpc::ServerContext* context,
                                           const v1::SubmitJobRequest* request, v1::Job* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  absl::StatusOr<v1::Job> job = jobs_->Submit(request->spec(), request->request_id());
  if (!job.ok()) return ToGrpc(job.status());
  *response = *std::move(job);
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::GetJob(grpc::ServerContext* context,
                                        const v1::GetJobRequest* request, v1::Job* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  absl::StatusOr<v1::Job> job = queries_.Job(request->job_id());
  if (!job.ok()) return ToGrpc(job.status());
  *response = *std::move(job);
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::ListJobs(grpc::ServerContext* context,
                                          const v1::ListJobsRequest* request,
                                          v1::ListJobsResponse* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  absl::StatusOr<v1::ListJobsResponse> jobs = queries_.ListJobs(*request);
  if (!jobs.ok()) return ToGrpc(jobs.status());
  *response = *std::move(jobs);
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::WatchJob(grpc::ServerContext* context,
                                          const v1::WatchJobRequest* request,
                                          grpc::ServerWriter<v1::WatchJobResponse>* writer) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  // Subscribed before the snapshot, so that no event falls between the two.
  std::shared_ptr<EventHub::Subscription> events = jobs_->Subscribe(request->job_id());
  // The snapshot fits one message, as GetJob's reply (JobQueries::Job).
  absl::StatusOr<v1::Job> job = queries_.Job(request->job_id());
  if (!job.ok()) return ToGrpc(job.status());
  v1::WatchJobResponse snapshot;
  *snapshot.mutable_snapshot() = *job;
  if (!writer->Write(snapshot) || v1::IsFinal(job->state())) return grpc::Status::OK;
  while (!context->IsCancelled()) {
    std::optional<v1::JobEvent> event = events->Next(absl::Milliseconds(500));
    if (!event) {
      // A final state stored without its event reaching us yet (it is published just after the
      // commit) ends the stream all the same, with that state, so the watcher sees the end.
      absl::StatusOr<v1::Job> now = queries_.StoredJob(request->job_id());
      if (now.ok() && v1::IsFinal(now->state())) {
        v1::WatchJobResponse message;
        v1::JobEvent& end = *message.mutable_event();
        end.set_job_id(now->id());
        end.set_kind(v1::JOB_EVENT_KIND_STATE);
        end.set_state(now->state());
        end.set_message(now->reason());
        *end.mutable_time() = now->updated_at();
        writer->Write(message);
        break;
      }
      continue;
    }
    v1::WatchJobResponse message;
    *message.mutable_event() = *event;
    if (!writer->Write(message)) break;
    if (event->kind() == v1::JOB_EVENT_KIND_STATE && v1::IsFinal(event->state())) break;
  }
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::CancelJob(grpc::ServerContext* context,
                                           const v1::CancelJobRequest* request, v1::Job* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  if (const std::string why = WhyNotPrintable(request->reason(), kMaxReasonLength); !why.empty()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "reason: " + why);
  }
  absl::StatusOr<v1::Job> job = jobs_->Cancel(request->job_id(), request->reason());
  if (!job.ok()) return ToGrpc(job.status());
  *response = *std::move(job);
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::GetGenerations(grpc::ServerContext* context,
                                                const v1::GetGenerationsRequest* request,
                                                v1::GetGenerationsResponse* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  absl::StatusOr<v1::GetGenerationsResponse> generations = queries_.Generations(*request);
  if (!generations.ok()) return ToGrpc(generations.status());
  *response = *std::move(generations);
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::GetIndividuals(grpc::ServerContext* context,
                                                const v1::GetIndividualsRequest* request,
                                                v1::GetIndividualsResponse* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  absl::StatusOr<v1::GetIndividualsResponse> individuals = queries_.Individuals(*request);
  if (!individuals.ok()) return ToGrpc(individuals.status());
  *response = *std::move(individuals);
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::GetBest(grpc::ServerContext* context,
                                         const v1::GetBestRequest* request,
                                         v1::GetBestResponse* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  absl::StatusOr<v1::GetBestResponse> best = queries_.Best(request->job_id());
  if (!best.ok()) return ToGrpc(best.status());
  *response = *std::move(best);
  return grpc::Status::OK;
}

grpc::ServerUnaryReactor* CoordinatorService::TraceGenome(grpc::CallbackServerContext* context,
                                                          const v1::TraceGenomeRequest* request,
                                                          v1::TraceGenomeResponse* response) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (grpc::Status s = token_.Check(*context); !s.ok()) {
    reactor->Finish(s);
    return reactor;
  }
  // The request, the response and the reactor stay valid until Finish, which the task calls
  // whether or not the client has cancelled meanwhile.
  const bool submitted = traces_.TrySubmit([this, request, response, reactor] {
    absl::StatusOr<v1::TraceGenomeResponse> trace = queries_.Trace(*request);
    if (!trace.ok()) {
      reactor->Finish(ToGrpc(trace.status()));
      return;
    }
    *response = *std::move(trace);
    reactor->Finish(grpc::Status::OK);
  });
  if (!submitted) {
    reactor->Finish(
        grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                     absl::StrCat("at most ", traces_.max(),
                                  " TraceGenome calls run at once; try again when one ends")));
  }
  return reactor;
}

grpc::Status CoordinatorService::GetValidation(grpc::ServerContext* context,
                                               const v1::GetValidationRequest* request,
                                               v1::Validation* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  absl::StatusOr<v1::Validation> validation = queries_.Validation(request->job_id());
  if (!validation.ok()) return ToGrpc(validation.status());
  *response = *std::move(validation);
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::GetParetoFront(grpc::ServerContext* context,
                                                const v1::GetParetoFrontRequest* request,
                                                v1::GetParetoFrontResponse* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  absl::StatusOr<v1::GetParetoFrontResponse> front = queries_.ParetoFront(*request);
  if (!front.ok()) return ToGrpc(front.status());
  *response = *std::move(front);
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::GetPath(grpc::ServerContext* context,
                                         const v1::GetPathRequest* request,
                                         v1::GetPathResponse* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  absl::StatusOr<v1::GetPathResponse> path = queries_.Path(*request);
  if (!path.ok()) return ToGrpc(path.status());
  *response = *std::move(path);
  return grpc::Status::OK;
}

}  // namespace pumatune::server

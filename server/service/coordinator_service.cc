#include "server/service/coordinator_service.h"

#include <optional>

#include "absl/strings/str_cat.h"
#include "pumatune/v1/job_states.h"
#include "server/jobs/spec/job_spec.h"
#include "server/jobs/spec/printable_text.h"
#include "server/service/status.h"

namespace pumatune::server {
namespace {

// A unary call: the token checked first, then `call`'s result as the reply or its error as the
// status.
template <typename Response, typename Call>
grpc::Status Unary(const TokenCheck& token, const grpc::ServerContext& context, Response* response,
                   Call call) {
  if (grpc::Status s = token.Check(context); !s.ok()) return s;
  absl::StatusOr<Response> result = call();
  if (!result.ok()) return ToGrpc(result.status());
  *response = *std::move(result);
  return grpc::Status::OK;
}

}  // namespace

grpc::Status CoordinatorService::SubmitJob(grpc::ServerContext* context,
                                           const v1::SubmitJobRequest* request, v1::Job* response) {
  return Unary(token_, *context, response,
               [&] { return jobs_->Submit(request->spec(), request->request_id()); });
}

grpc::Status CoordinatorService::GetJob(grpc::ServerContext* context,
                                        const v1::GetJobRequest* request, v1::Job* response) {
  return Unary(token_, *context, response, [&] { return queries_.Job(request->job_id()); });
}

grpc::Status CoordinatorService::ListJobs(grpc::ServerContext* context,
                                          const v1::ListJobsRequest* request,
                                          v1::ListJobsResponse* response) {
  return Unary(token_, *context, response, [&] { return queries_.ListJobs(*request); });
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
  return Unary(token_, *context, response, [&]() -> absl::StatusOr<v1::Job> {
    if (const std::string why = WhyNotPrintable(request->reason(), kMaxReasonLength);
        !why.empty()) {
      return absl::InvalidArgumentError("reason: " + why);
    }
    return jobs_->Cancel(request->job_id(), request->reason());
  });
}

grpc::Status CoordinatorService::GetGenerations(grpc::ServerContext* context,
                                                const v1::GetGenerationsRequest* request,
                                                v1::GetGenerationsResponse* response) {
  return Unary(token_, *context, response, [&] { return queries_.Generations(*request); });
}

grpc::Status CoordinatorService::GetIndividuals(grpc::ServerContext* context,
                                                const v1::GetIndividualsRequest* request,
                                                v1::GetIndividualsResponse* response) {
  return Unary(token_, *context, response, [&] { return queries_.Individuals(*request); });
}

grpc::Status CoordinatorService::GetBest(grpc::ServerContext* context,
                                         const v1::GetBestRequest* request,
                                         v1::GetBestResponse* response) {
  return Unary(token_, *context, response, [&] { return queries_.Best(request->job_id()); });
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
  return Unary(token_, *context, response, [&] { return queries_.Validation(request->job_id()); });
}

grpc::Status CoordinatorService::GetParetoFront(grpc::ServerContext* context,
                                                const v1::GetParetoFrontRequest* request,
                                                v1::GetParetoFrontResponse* response) {
  return Unary(token_, *context, response, [&] { return queries_.ParetoFront(*request); });
}

grpc::Status CoordinatorService::GetPath(grpc::ServerContext* context,
                                         const v1::GetPathRequest* request,
                                         v1::GetPathResponse* response) {
  return Unary(token_, *context, response, [&] { return queries_.Path(*request); });
}

}  // namespace pumatune::server

#include "server/service/coordinator_service.h"

#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "pumatune/v1/job_states.h"
#include "server/jobs/job_spec.h"
#include "server/jobs/printable_text.h"
#include "server/service/status.h"

namespace pumatune::server {
namespace {

constexpr uint32_t kMaxPageSize = 1000;
constexpr size_t kMaxHistoryPoints = 1000;  // GetPath: points whose GA history one reply holds

grpc::Status Invalid(const std::string& message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, message);
}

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

}  // namespace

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
  absl::StatusOr<v1::Job> job = jobs_->store()->GetJob(request->job_id());
  if (!job.ok()) return ToGrpc(job.status());
  FitReply(*job);
  *response = *std::move(job);
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::ListJobs(grpc::ServerContext* context,
                                          const v1::ListJobsRequest* request,
                                          v1::ListJobsResponse* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  if (request->page_size() > kMaxPageSize) {
    return Invalid(
        absl::StrCat("page_size: must be at most ", kMaxPageSize, ", got ", request->page_size()));
  }
  if (!v1::JobState_IsValid(request->state())) {
    return Invalid(absl::StrCat("state: unknown value ", request->state()));
  }
  store::JobFilter filter{request->state(), request->name()};
  store::PageRequest page{static_cast<int>(request->page_size()), request->page_token()};
  absl::StatusOr<store::JobPage> result = jobs_->store()->ListJobs(filter, page);
  if (!result.ok()) return ToGrpc(result.status());
  // A page also ends before the reply outgrows what a client accepts by default; the next page
  // starts after the last job sent (the store's token is that job's id).
  for (v1::Job& job : result->jobs) FitReply(job);
  response->set_next_page_token(result->next_page_token);
  if (FillReply(result->jobs, 0, response->mutable_jobs())) {
    response->set_next_page_token(absl::StrCat(response->jobs(response->jobs_size() - 1).id()));
  }
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::WatchJob(grpc::ServerContext* context,
                                          const v1::WatchJobRequest* request,
                                          grpc::ServerWriter<v1::WatchJobResponse>* writer) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  // Subscribed before the snapshot, so that no event falls between the two.
  std::shared_ptr<EventHub::Subscription> events = jobs_->Subscribe(request->job_id());
  absl::StatusOr<v1::Job> job = jobs_->store()->GetJob(request->job_id());
  if (!job.ok()) return ToGrpc(job.status());
  v1::WatchJobResponse snapshot;
  *snapshot.mutable_snapshot() = *job;
  if (!writer->Write(snapshot) || v1::IsFinal(job->state())) return grpc::Status::OK;
  while (!context->IsCancelled()) {
    std::optional<v1::JobEvent> event = events->Next(absl::Milliseconds(500));
    if (!event) {
      // A final state stored without its event reaching us yet (it is published just after the
      // commit) ends the stream all the same, with that state, so the watcher sees the end.
      absl::StatusOr<v1::Job> now = jobs_->store()->GetJob(request->job_id());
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
  absl::StatusOr<std::vector<v1::GenerationRecord>> records =
      jobs_->store()->GetGenerations(request->job_id());
  if (!records.ok()) return ToGrpc(records.status());
  if (std::optional<uint32_t> next =
          FillReply(*records, request->from_generation(), response->mutable_generations())) {
    response->set_next_generation(*next);
  }
  return grpc::Status::OK;
}

grpc::Status CoordinatorService::GetIndividuals(grpc::ServerContext* context,
                                                const v1::GetIndividualsRequest* request,
                                                v1::GetIndividualsResponse* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  store::JobStore* store = jobs_->store();
  int generation = 0;
  if (request->has_generation()) {
    generation = static_cast<int>(request->generation());
  } else {
    absl::StatusOr<std::optional<int>> last = store->LastCommittedGeneration(request->job_id());
    if (!last.ok()) return ToGrpc(last.status());
    if (!last->has_value()) return grpc::Status::OK;
    generation = **last;
  }
  absl::StatusOr<store::StoredGeneration> stored =
      store->LoadGeneration(request->job_id(), generation);
  if (!stored.ok()) return ToGrpc(stored.status());
  std::vector<v1::Individual> selected;
  for (v1::Individual& ind : stored->individuals) {
    if (request->has_island() && ind.island() != request->island()) continue;
    selected.push_back(std::move(ind));
  }
  if (std::optional<uint32_t> next =
          FillReply(selected, request->from_index(), response->mutable_individuals())) {
    response->set_next_index(*next);
  }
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

grpc::Status CoordinatorService::TraceGenome(grpc::ServerContext* context,
                                             const v1::TraceGenomeRequest* request,
                                             v1::TraceGenomeResponse* response) {
  if (grpc::Status s = token_.Check(*context); !s.ok()) return s;
  const CallLimit::Slot slot(traces_);
  if (!slot.entered()) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        absl::StrCat("at most ", traces_.max(),
                                     " TraceGenome calls run at once; try again when one ends"));
  }
  absl::StatusOr<v1::TraceGenomeResponse> trace = queries_.Trace(*request);
  if (!trace.ok()) return ToGrpc(trace.status());
  *response = *std::move(trace);
  return grpc::Status::OK;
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
  store::JobStore* store = jobs_->store();
  absl::StatusOr<v1::Job> job = store->GetJob(request->job_id());
  if (!job.ok()) return ToGrpc(job.status());
  if (!job->spec().has_path()) {
    return Invalid(absl::StrCat("job_id: job ", job->id(), " is not a path job"));
  }
  const uint32_t n = job->path().points();
  if (request->history_points_size() > static_cast<int>(kMaxHistoryPoints)) {
    return Invalid(absl::StrCat("history_points: at most ", kMaxHistoryPoints, ", got ",
                                request->history_points_size()));
  }
  for (int i = 0; i < request->history_points_size(); ++i) {
    const uint32_t k = request->history_points(i);
    if (k < 1 || k > n) {
      return Invalid(absl::StrCat("history_points[", i, "]: points are 1..", n, ", got ", k));
    }
  }
  absl::StatusOr<std::vector<v1::Waypoint>> waypoints = store->GetWaypoints(job->id());
  if (!waypoints.ok()) return ToGrpc(waypoints.status());
  absl::StatusOr<std::vector<v1::PathPointGeneration>> history = store->GetPointHistory(
      job->id(),
      std::vector<uint32_t>(request->history_points().begin(), request->history_points().end()));
  if (!history.ok()) return ToGrpc(history.status());
  absl::StatusOr<std::vector<v1::TrackedSample>> track = store->GetTrack(job->id());
  if (!track.ok()) return ToGrpc(track.status());
  *response->mutable_summary() = job->path();
  for (v1::Waypoint& w : *waypoints) {
    if (w.index() == 0) {
      *response->mutable_start() = std::move(w);
    } else {
      *response->add_waypoints() = std::move(w);
    }
  }
  for (v1::PathPointGeneration& g : *history) *response->add_history() = std::move(g);
  for (v1::TrackedSample& t : *track) *response->add_track() = std::move(t);
  return grpc::Status::OK;
}

}  // namespace pumatune::server

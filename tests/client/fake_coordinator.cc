#include "tests/client/fake_coordinator.h"

#include <grpcpp/health_check_service_interface.h>

#include <map>
#include <mutex>

namespace pumatune::cli::test {

using grpc::ServerContext;
using grpc::Status;
using grpc::StatusCode;

class FakeCoordinator::Service final : public v1::Coordinator::Service {
 public:
  explicit Service(std::string token) : token_(std::move(token)) {}

  Status SubmitJob(ServerContext* context, const v1::SubmitJobRequest* request,
                   v1::Job* reply) override {
    if (Status s = Authorize(*context); !s.ok()) return s;
    if (request->spec().ga().islands() > 64) {
      return {StatusCode::INVALID_ARGUMENT,
              "ga.islands: at most 64, got " + std::to_string(request->spec().ga().islands())};
    }
    std::lock_guard lock(mutex_);
    v1::Job job;
    job.set_id(static_cast<int64_t>(jobs_.size()) + 1);
    *job.mutable_spec() = request->spec();
    job.set_state(v1::JOB_STATE_QUEUED);
    job.mutable_created_at()->set_seconds(1'800'000'000 + job.id());
    *job.mutable_updated_at() = job.created_at();
    jobs_[job.id()] = job;
    *reply = job;
    return Status::OK;
  }

  Status GetJob(ServerContext* context, const v1::GetJobRequest* request, v1::Job* reply) override {
    if (Status s = Authorize(*context); !s.ok()) return s;
    return Find(request->job_id(), reply);
  }

  Status ListJobs(ServerContext* context, const v1::ListJobsRequest* request,
                  v1::ListJobsResponse* reply) override {
    if (Status s = Authorize(*context); !s.ok()) return s;
    std::lock_guard lock(mutex_);
    // Newest first, page_size at a time; the token is the id to continue below.
    int64_t below = request->page_token().empty() ? INT64_MAX : std::stoll(request->page_token());
    const uint32_t page_size = request->page_size() == 0 ? 50 : request->page_size();
    for (auto it = jobs_.rbegin(); it != jobs_.rend(); ++it) {
      if (it->first >= below) continue;
      if (request->state() != v1::JOB_STATE_UNSPECIFIED && it->second.state() != request->state())
        continue;
      if (static_cast<uint32_t>(reply->jobs_size()) == page_size) {
        reply->set_next_page_token(std::to_string(below));
        break;
      }
      *reply->add_jobs() = it->second;
      below = it->first;
    }
    return Status::OK;
  }

  Status WatchJob(ServerContext* context, const v1::WatchJobRequest* request,
                  grpc::ServerWriter<v1::WatchJobResponse>* writer) override {
    if (Status s = Authorize(*context); !s.ok()) return s;
    v1::Job job;
    if (Status s = Find(request->job_id(), &job); !s.ok()) return s;
    job.set_state(v1::JOB_STATE_RUNNING);
    v1::WatchJobResponse message;
    *message.mutable_snapshot() = job;
    writer->Write(message);
    uint64_t seq = 0;
    auto event = [&](v1::JobEventKind kind) {
      v1::JobEvent e;
      e.set_job_id(job.id());
      e.set_seq(++seq);
      e.mutable_time()->set_seconds(1'800'000'000 + seq);
      e.set_kind(kind);
      return e;
    };
    v1::JobEvent running = event(v1::JOB_EVENT_KIND_STATE);
    running.set_state(v1::JOB_STATE_RUNNING);
    *message.mutable_event() = running;
    writer->Write(message);
    const uint32_t generations =
        job.spec().stopping().generations() == 0 ? 20 : job.spec().stopping().generations();
    for (uint32_t g = 0; g <= generations; ++g) {
      v1::JobEvent e = event(v1::JOB_EVENT_KIND_GENERATION);
      *e.mutable_generation() = Generation(g);
      *message.mutable_event() = e;
      writer->Write(message);
    }
    v1::JobEvent end = event(v1::JOB_EVENT_KIND_STATE);
    const bool fail = job.spec().name() == "fail";
    end.set_state(fail ? v1::JOB_STATE_FAILED : v1::JOB_STATE_SUCCEEDED);
    end.set_message(fail ? "a worker reported an error" : "generations");
    *message.mutable_event() = end;
    writer->Write(message);
    return Status::OK;
  }

  Status CancelJob(ServerContext* context, const v1::CancelJobRequest* request,
                   v1::Job* reply) override {
    if (Status s = Authorize(*context); !s.ok()) return s;
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(request->job_id());
    if (it == jobs_.end()) return {StatusCode::NOT_FOUND, "no such job"};
    it->second.set_state(v1::JOB_STATE_CANCELLED);
    it->second.set_reason(request->reason().empty() ? "cancelled by client" : request->reason());
    *reply = it->second;
    return Status::OK;
  }

  Status GetGenerations(ServerContext* context, const v1::GetGenerationsRequest* request,
                        v1::GetGenerationsResponse* reply) override {
    if (Status s = Authorize(*context); !s.ok()) return s;
    v1::Job job;
    if (Status s = Find(request->job_id(), &job); !s.ok()) return s;
    *reply = FakeCoordinator::Generations();
    return Status::OK;
  }

  Status GetBest(ServerContext* context, const v1::GetBestRequest* request,
                 v1::GetBestResponse* reply) override {
    if (Status s = Authorize(*context); !s.ok()) return s;
    v1::Job job;
    if (Status s = Find(request->job_id(), &job); !s.ok()) return s;
    reply->set_parameterization(v1::PARAMETERIZATION_DIAGONAL);
    for (int g = 0; g < 35; ++g) reply->add_gains(g + 1);
    *reply->mutable_best()->mutable_genome() = reply->gains();
    reply->mutable_best()->set_fitness(0.125);
    reply->mutable_best()->set_generation(2);
    reply->mutable_best()->set_island(1);
    return Status::OK;
  }

 private:
  Status Authorize(const ServerContext& context) const {
    if (token_.empty()) return Status::OK;
    const auto& metadata = context.client_metadata();
    const auto it = metadata.find("authorization");
    if (it == metadata.end() ||
        std::string(it->second.data(), it->second.size()) != "Bearer " + token_) {
      return {StatusCode::UNAUTHENTICATED, "missing or wrong token"};
    }
    return Status::OK;
  }

  Status Find(int64_t id, v1::Job* job) {
    std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return {StatusCode::NOT_FOUND, "job " + std::to_string(id)};
    *job = it->second;
    return Status::OK;
  }

  const std::string token_;
  std::mutex mutex_;
  std::map<int64_t, v1::Job> jobs_;
};

FakeCoordinator::FakeCoordinator(std::string token)
    : service_(std::make_unique<Service>(std::move(token))) {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::ServerBuilder builder;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
  builder.RegisterService(service_.get());
  server_ = builder.BuildAndStart();
}

FakeCoordinator::~FakeCoordinator() { server_->Shutdown(); }

void FakeCoordinator::SetServing(bool serving) {
  server_->GetHealthCheckService()->SetServingStatus(serving);
}

std::string FakeCoordinator::address() const { return "127.0.0.1:" + std::to_string(port_); }

v1::GenerationRecord FakeCoordinator::Generation(uint32_t g) {
  v1::GenerationRecord record;
  record.set_job_id(1);
  record.set_generation(g);
  for (uint32_t i = 0; i < 2; ++i) {
    v1::IslandStats& s = *record.add_islands();
    s.set_island(i);
    s.set_best(1.0 / (g + 1) + i);
    s.set_mean(2.0 / 3);
    s.set_worst(4);
    s.set_std(0.5);
    s.set_evaluations(60);
    s.set_wall_time_s(0.25);
  }
  return record;
}

v1::GetGenerationsResponse FakeCoordinator::Generations() {
  v1::GetGenerationsResponse response;
  for (uint32_t g = 0; g < 3; ++g) *response.add_generations() = Generation(g);
  return response;
}

}  // namespace pumatune::cli::test

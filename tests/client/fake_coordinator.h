// An in-process stand-in for pumatune-coordinator on 127.0.0.1 with a free port, serving canned
// answers, so that the CLI's job commands can be run as subprocesses against it. It checks the
// token like the real one (`authorization: Bearer <token>`) and serves gRPC health checking.
//   - SubmitJob stores the spec as a QUEUED job (ids 1, 2, ...); ga.islands > 64 is
//     INVALID_ARGUMENT naming the field.
//   - WatchJob sends the job RUNNING, a RUNNING event, generations 0..G of 2 islands one second
//     apart, then SUCCEEDED, or FAILED for a job named "fail".
//   - GetGenerations: generations 0..2 of 2 islands. GetBest: 35 diagonal gains 1, 2, ..., 35.
//   - An unknown job id is NOT_FOUND.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "pumatune/v1/coordinator.grpc.pb.h"

namespace pumatune::cli::test {

class FakeCoordinator {
 public:
  explicit FakeCoordinator(std::string token = "");
  ~FakeCoordinator();

  std::string address() const;
  // The health status of the whole server ("" service); SERVING at the start.
  void SetServing(bool serving);
  // What GetGenerations answers for any job.
  static v1::GetGenerationsResponse Generations();
  // The record of generation g, of 2 islands.
  static v1::GenerationRecord Generation(uint32_t g);

 private:
  class Service;
  std::unique_ptr<Service> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
};

}  // namespace pumatune::cli::test

// The coordinator's outbound side of one connected worker, implemented over the gRPC stream by
// the service layer.
#pragma once

#include "pumatune/v1/worker.pb.h"

namespace pumatune::server {

class WorkerLink {
 public:
  virtual ~WorkerLink() = default;
  // Queues `message` for the worker without blocking; false once the stream is gone.
  virtual bool Send(const v1::CoordinatorMessage& message) = 0;
  // Ends the stream from the coordinator's side (a quarantined worker); Disconnect follows.
  virtual void Close() = 0;
};

}  // namespace pumatune::server

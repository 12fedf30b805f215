// Fan-out of job events to the clients watching them (WatchJob). A watcher that falls behind by
// more than kMaxBacklog events loses the oldest generation events, never a state change.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::server {

class EventHub {
 public:
  static constexpr size_t kMaxBacklog = 1000;

  class Subscription {
   public:
    // The next event, or nullopt after `timeout` without one.
    std::optional<v1::JobEvent> Next(absl::Duration timeout);

   private:
    friend class EventHub;
    void Push(const v1::JobEvent& event);
    absl::Mutex mu_;
    std::deque<v1::JobEvent> events_ ABSL_GUARDED_BY(mu_);
  };

  // Events of `job_id` published from now on; unsubscribed when the last owner drops it (so that
  // watching ids that never publish, missing ones, leaves nothing behind). The hub must outlive
  // its subscriptions.
  std::shared_ptr<Subscription> Subscribe(int64_t job_id);
  void Publish(const v1::JobEvent& event);
  // The jobs with at least one subscription.
  size_t watched_jobs();

 private:
  void Unsubscribe(int64_t job_id);

  absl::Mutex mu_;
  std::map<int64_t, std::vector<std::weak_ptr<Subscription>>> subscribers_ ABSL_GUARDED_BY(mu_);
};

}  // namespace pumatune::server

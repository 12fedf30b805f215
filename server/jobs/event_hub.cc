#include "server/jobs/event_hub.h"

#include <algorithm>

namespace pumatune::server {

std::optional<v1::JobEvent> EventHub::Subscription::Next(absl::Duration timeout) {
  absl::MutexLock lock(&mu_);
  const auto ready = [](std::deque<v1::JobEvent>* e) { return !e->empty(); };
  if (!mu_.AwaitWithTimeout(absl::Condition(+ready, &events_), timeout)) return std::nullopt;
  v1::JobEvent event = std::move(events_.front());
  events_.pop_front();
  return event;
}

void EventHub::Subscription::Push(const v1::JobEvent& event) {
  absl::MutexLock lock(&mu_);
  if (events_.size() >= kMaxBacklog) {
    auto oldest = std::find_if(events_.begin(), events_.end(), [](const v1::JobEvent& e) {
      return e.kind() == v1::JOB_EVENT_KIND_GENERATION;
    });
    if (oldest != events_.end()) events_.erase(oldest);
  }
  events_.push_back(event);
}

std::shared_ptr<EventHub::Subscription> EventHub::Subscribe(int64_t job_id) {
  // Not make_shared: the weak_ptr left in subscribers_ would keep the whole block alive.
  std::shared_ptr<Subscription> subscription(new Subscription, [this, job_id](Subscription* s) {
    delete s;
    Unsubscribe(job_id);
  });
  absl::MutexLock lock(&mu_);
  subscribers_[job_id].push_back(subscription);
  return subscription;
}

void EventHub::Unsubscribe(int64_t job_id) {
  absl::MutexLock lock(&mu_);
  auto it = subscribers_.find(job_id);
  if (it == subscribers_.end()) return;
  std::vector<std::weak_ptr<Subscription>>& subs = it->second;
  subs.erase(std::remove_if(subs.begin(), subs.end(),
                            [](const std::weak_ptr<Subscription>& w) { return w.expired(); }),
             subs.end());
  if (subs.empty()) subscribers_.erase(it);
}

size_t EventHub::watched_jobs() {
  absl::MutexLock lock(&mu_);
  return subscribers_.size();
}

void EventHub::Publish(const v1::JobEvent& event) {
  std::vector<std::shared_ptr<Subscription>> live;
  {
    absl::MutexLock lock(&mu_);
    auto it = subscribers_.find(event.job_id());
    if (it == subscribers_.end()) return;
    std::vector<std::weak_ptr<Subscription>>& subs = it->second;
    for (const std::weak_ptr<Subscription>& w : subs) {
      if (std::shared_ptr<Subscription> s = w.lock()) live.push_back(std::move(s));
    }
    subs.erase(std::remove_if(subs.begin(), subs.end(),
                              [](const std::weak_ptr<Subscription>& w) { return w.expired(); }),
               subs.end());
    if (subs.empty()) subscribers_.erase(it);
  }
  for (const std::shared_ptr<Subscription>& s : live) s->Push(event);
}

}  // namespace pumatune::server

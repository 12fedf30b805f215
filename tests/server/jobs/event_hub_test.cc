// EventHub: subscribers get the events of their job; a dropped subscription leaves nothing
// behind, so that watching ids that never publish (missing jobs) does not grow the hub.
#include "server/jobs/event_hub.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace pumatune::server {
namespace {

v1::JobEvent Event(int64_t job_id, const char* message) {
  v1::JobEvent e;
  e.set_job_id(job_id);
  e.set_kind(v1::JOB_EVENT_KIND_MESSAGE);
  e.set_message(message);
  return e;
}

TEST(EventHub, SubscribersGetTheirJobsEventsOnly) {
  EventHub hub;
  std::shared_ptr<EventHub::Subscription> one = hub.Subscribe(1), two = hub.Subscribe(2);
  hub.Publish(Event(1, "a"));
  hub.Publish(Event(2, "b"));
  EXPECT_EQ(one->Next(absl::ZeroDuration())->message(), "a");
  EXPECT_FALSE(one->Next(absl::ZeroDuration()).has_value());
  EXPECT_EQ(two->Next(absl::ZeroDuration())->message(), "b");
}

TEST(EventHub, DroppedSubscriptionsOfIdsThatNeverPublishLeaveNothing) {
  EventHub hub;
  std::shared_ptr<EventHub::Subscription> kept = hub.Subscribe(7);
  for (int64_t id = 1000; id < 41000; ++id) {
    std::shared_ptr<EventHub::Subscription> watch = hub.Subscribe(id);
  }
  {
    std::vector<std::shared_ptr<EventHub::Subscription>> same;
    for (int k = 0; k < 3; ++k) same.push_back(hub.Subscribe(7));
    EXPECT_EQ(hub.watched_jobs(), 1u);
  }
  EXPECT_EQ(hub.watched_jobs(), 1u);
  hub.Publish(Event(7, "still here"));
  EXPECT_EQ(kept->Next(absl::ZeroDuration())->message(), "still here");
  kept.reset();
  EXPECT_EQ(hub.watched_jobs(), 0u);
}

}  // namespace
}  // namespace pumatune::server

// CallLimit: the max + 1-th concurrent call is refused, and a slot is free again once its call
// ends; slots taken from several threads never exceed the limit.
#include "server/service/call_limit.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace pumatune::server {
namespace {

TEST(CallLimit, RefusesBeyondTheLimitAndFreesOnReturn) {
  CallLimit limit(2);
  {
    const CallLimit::Slot a(limit), b(limit);
    EXPECT_TRUE(a.entered());
    EXPECT_TRUE(b.entered());
    const CallLimit::Slot c(limit);
    EXPECT_FALSE(c.entered());
  }
  const CallLimit::Slot d(limit);
  EXPECT_TRUE(d.entered());
}

TEST(CallLimit, ConcurrentHoldersNeverExceedTheLimit) {
  CallLimit limit(3);
  std::atomic<int> holding{0}, most{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 20000; ++i) {
        const CallLimit::Slot slot(limit);
        if (!slot.entered()) continue;
        const int now = ++holding;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
        --holding;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_LE(most.load(), 3);
  EXPECT_GE(most.load(), 1);
}

}  // namespace
}  // namespace pumatune::server

// BoundedExecutor: tasks run on its threads, at most `threads` at once; one offered while every
// thread has a task is refused, and a thread is free again once its task has finished; the
// destructor waits for the tasks accepted. States are waited for, never slept on.
#include "server/service/bounded_executor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "absl/synchronization/barrier.h"
#include "absl/synchronization/notification.h"

namespace pumatune::server {
namespace {

TEST(BoundedExecutor, RunsTasksOffTheCallersThread) {
  BoundedExecutor executor(2);
  EXPECT_EQ(executor.max(), 2);
  absl::Notification ran;
  std::thread::id runner;
  ASSERT_TRUE(executor.TrySubmit([&] {
    runner = std::this_thread::get_id();
    ran.Notify();
  }));
  ran.WaitForNotification();
  EXPECT_NE(runner, std::this_thread::get_id());
}

TEST(BoundedExecutor, RefusesWhenEveryThreadHasATaskAndAcceptsOnceOneEnds) {
  BoundedExecutor executor(2);
  absl::Notification release;
  absl::Barrier* started = new absl::Barrier(3);  // both tasks and the test
  auto blocking = [&] {
    if (started->Block()) delete started;
    release.WaitForNotification();
  };
  ASSERT_TRUE(executor.TrySubmit(blocking));
  ASSERT_TRUE(executor.TrySubmit(blocking));
  if (started->Block()) delete started;  // both are running
  bool ran = false;
  EXPECT_FALSE(executor.TrySubmit([&] { ran = true; }));
  EXPECT_FALSE(executor.TrySubmit([&] { ran = true; }));
  release.Notify();
  executor.WaitIdle();
  EXPECT_FALSE(ran);  // a refused task is dropped, not queued
  absl::Notification third;
  ASSERT_TRUE(executor.TrySubmit([&] { third.Notify(); }));
  third.WaitForNotification();
}

TEST(BoundedExecutor, ConcurrentSubmittersNeverRunMoreThanTheLimit) {
  constexpr int kLimit = 3;
  BoundedExecutor executor(kLimit);
  std::atomic<int> running{0}, most{0}, ran{0}, accepted{0};
  std::vector<std::thread> submitters;
  for (int t = 0; t < 6; ++t) {
    submitters.emplace_back([&] {
      for (int i = 0; i < 2000; ++i) {
        const bool ok = executor.TrySubmit([&] {
          const int now = ++running;
          int seen = most.load();
          while (now > seen && !most.compare_exchange_weak(seen, now)) {
          }
          ++ran;
          --running;
        });
        if (ok) ++accepted;
      }
    });
  }
  for (std::thread& t : submitters) t.join();
  executor.WaitIdle();
  EXPECT_EQ(ran.load(), accepted.load());  // every task accepted ran, once
  EXPECT_GE(accepted.load(), 1);
  EXPECT_LE(most.load(), kLimit);
}

TEST(BoundedExecutor, TheDestructorWaitsForTheTasksAccepted) {
  auto executor = std::make_unique<BoundedExecutor>(2);
  absl::Notification started, release;
  std::atomic<bool> finished{false};
  ASSERT_TRUE(executor->TrySubmit([&] {
    started.Notify();
    release.WaitForNotification();
    finished = true;
  }));
  started.WaitForNotification();
  std::atomic<bool> destroyed{false};
  std::thread destroy([&] {
    executor.reset();  // joins its threads, so the task has returned
    EXPECT_TRUE(finished.load());
    destroyed = true;
  });
  EXPECT_FALSE(destroyed.load());  // the task cannot finish before the release
  release.Notify();
  destroy.join();
  EXPECT_TRUE(destroyed.load());
  EXPECT_TRUE(finished.load());
}

TEST(BoundedExecutor, AnIdleExecutorIsDestroyedAtOnce) {
  { BoundedExecutor executor(4); }
  BoundedExecutor executor(1);
  executor.WaitIdle();
}

}  // namespace
}  // namespace pumatune::server

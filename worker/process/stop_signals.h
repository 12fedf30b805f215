// SIGTERM, SIGINT and SIGHUP as ordinary events: blocked in every thread and taken by one thread
// with sigtimedwait, so that nothing runs in a signal handler. Every pumatune server uses it.
#pragma once

#include <atomic>
#include <functional>
#include <thread>

namespace pumatune::process {

// Blocks SIGTERM, SIGINT and SIGHUP in the calling thread and every thread it starts afterwards:
// call it first in main, before gRPC starts its threads.
void BlockStopSignals();

// Calls `on_signal(signo)` on its own thread for each SIGTERM, SIGINT or SIGHUP, until destroyed.
class StopSignalThread {
 public:
  explicit StopSignalThread(std::function<void(int)> on_signal);
  ~StopSignalThread();
  StopSignalThread(const StopSignalThread&) = delete;
  StopSignalThread& operator=(const StopSignalThread&) = delete;

 private:
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace pumatune::process

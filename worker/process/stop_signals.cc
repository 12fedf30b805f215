#include "worker/process/stop_signals.h"

#include <pthread.h>
#include <signal.h>

#include <ctime>
#include <utility>

namespace pumatune::process {
namespace {

sigset_t StopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  return set;
}

}  // namespace

void BlockStopSignals() {
  const sigset_t set = StopSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

StopSignalThread::StopSignalThread(std::function<void(int)> on_signal)
    : thread_([this, on_signal = std::move(on_signal)] {
        const sigset_t set = StopSignals();
        // Wakes every 100 ms to see whether it is being destroyed.
        const timespec poll = {0, 100'000'000};
        while (!done_) {
          const int signo = sigtimedwait(&set, nullptr, &poll);
          if (signo > 0) on_signal(signo);
        }
      }) {}

StopSignalThread::~StopSignalThread() {
  done_ = true;
  thread_.join();
}

}  // namespace pumatune::process

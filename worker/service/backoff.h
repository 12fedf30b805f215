// Reconnection delays: exponential from `initial` doubling to `max`, each scaled by a jitter in
// [0.8, 1.2] drawn deterministically from (seed, attempt), so that workers started together do
// not dial in lockstep while one worker's delays stay reproducible.
#pragma once

#include <cstdint>

namespace pumatune::worker {

class Backoff {
 public:
  explicit Backoff(uint64_t seed, double initial = 0.1, double max = 5.0)
      : seed_(seed), initial_(initial), max_(max) {}

  // s to wait before the next attempt; at most `max`.
  double Next();
  // After a successful connection: the next delay is `initial` again.
  void Reset() { attempt_ = 0; }

 private:
  const uint64_t seed_;
  const double initial_, max_;  // s
  uint64_t attempt_ = 0;
};

}  // namespace pumatune::worker

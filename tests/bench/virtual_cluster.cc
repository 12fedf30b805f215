#include "tests/bench/virtual_cluster.h"

#include <algorithm>
#include <cassert>

namespace pumatune::bench {

VirtualCluster::VirtualCluster(int workers) : workers_(workers) {
  assert(workers >= 1);
  for (int w = 0; w < workers; ++w) free_.emplace(0.0, w);
}

VirtualCluster::Placement VirtualCluster::Submit(double release, double cost) {
  assert(release >= last_release_ && cost >= 0);
  last_release_ = release;
  const auto [free_at, worker] = free_.top();
  free_.pop();
  const double start = std::max(release, free_at);
  const double completion = start + cost;
  free_.emplace(completion, worker);
  makespan_ = std::max(makespan_, completion);
  ++tasks_;
  return {worker, start, completion};
}

}  // namespace pumatune::bench

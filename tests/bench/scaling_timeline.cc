#include "tests/bench/scaling_timeline.h"

#include <algorithm>
#include <utility>

namespace pumatune::bench {

TargetTimes::TargetTimes(std::vector<double> targets)
    : targets_(std::move(targets)), cpu_s_(targets_.size()), steps_(targets_.size()) {}

void TargetTimes::Completed(double best, double cpu_s, double steps) {
  for (size_t k = 0; k < targets_.size(); ++k) {
    if (!(best <= targets_[k])) continue;
    cpu_s_[k] = std::min(cpu_s_[k].value_or(cpu_s), cpu_s);
    steps_[k] = std::min(steps_[k].value_or(steps), steps);
  }
}

Trace::Trace(std::FILE* file) : file_(file) {
  if (file_ == nullptr) return;
  std::fprintf(file_,
               "search\tworkers\tbatch\ttask\tworker\trelease_s\tcost_s\tstart_s\tcompletion_s"
               "\tcost_steps\n");
}

void Trace::Task(const std::string& search, int workers, int64_t batch, int task, int worker,
                 double release_s, double cost_s, double start_s, double completion_s,
                 double cost_steps) {
  if (file_ == nullptr) return;
  std::fprintf(file_, "%s\t%d\t%lld\t%d\t%d\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\n", search.c_str(),
               workers, static_cast<long long>(batch), task, worker, release_s, cost_s, start_s,
               completion_s, cost_steps);
}

}  // namespace pumatune::bench

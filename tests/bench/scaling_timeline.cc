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
               "search\tworkers\tbatch\tunit\ttask\tworker_s\trelease_s\tcost_s\tstart_s"
               "\tcompletion_s\tworker_steps\trelease_steps\tcost_steps\tstart_steps"
               "\tcompletion_steps\n");
}

void Trace::Task(const std::string& search, int workers, const TracedTask& task) {
  if (file_ == nullptr) return;
  std::fprintf(file_, "%s\t%d\t%lld\t%d\t%d", search.c_str(), workers,
               static_cast<long long>(task.batch), task.unit, task.task);
  for (const TracedTask::Clock& c : {task.cpu, task.steps}) {
    std::fprintf(file_, "\t%d\t%.17g\t%.17g\t%.17g\t%.17g", c.worker, c.release, c.cost, c.start,
                 c.completion);
  }
  std::fprintf(file_, "\n");
}

}  // namespace pumatune::bench

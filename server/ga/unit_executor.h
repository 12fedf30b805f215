// Where the engine's units of work run (engine.h): a unit is one island's generation, its new
// candidates scored through the evaluator. The engine starts units as their islands become ready
// and takes them back one at a time; what it computes does not depend on the order they finish
// in, so an executor may run them in any order, or at once on several threads.
#pragma once

#include <deque>
#include <functional>
#include <utility>

#include "absl/status/status.h"

namespace pumatune::ga {

class UnitExecutor {
 public:
  using Work = std::function<absl::Status()>;
  virtual ~UnitExecutor() = default;

  // Starts unit `id`. `work` may run on another thread; it must not call the executor.
  virtual void Start(int id, Work work) = 0;
  // Blocks until a started unit that Next has not returned is done: its id and the status its
  // work returned. Requires one.
  virtual std::pair<int, absl::Status> Next() = 0;
  // Forgets every started unit that Next has not returned: waits for those already running and
  // never runs the others.
  virtual void Drain() = 0;
};

// Runs each unit in the caller's thread when Next asks for one, in the order started: the
// engine's default, one batch at a time as a plain loop would.
class InlineExecutor final : public UnitExecutor {
 public:
  void Start(int id, Work work) override { queue_.emplace_back(id, std::move(work)); }
  std::pair<int, absl::Status> Next() override {
    std::pair<int, Work> unit = std::move(queue_.front());
    queue_.pop_front();
    return {unit.first, unit.second()};
  }
  void Drain() override { queue_.clear(); }

 private:
  std::deque<std::pair<int, Work>> queue_;
};

}  // namespace pumatune::ga

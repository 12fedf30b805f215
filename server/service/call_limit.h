// At most `max` calls of one kind at once (a Backup copies the whole file): a call beyond the
// limit is refused at once rather than queued, so that a flood of calls neither starves the jobs
// nor piles up threads.
#pragma once

#include <atomic>

namespace pumatune::server {

class CallLimit {
 public:
  explicit CallLimit(int max) : max_(max) {}

  // Held for the length of one call; `entered()` false when the limit was reached.
  class Slot {
   public:
    explicit Slot(CallLimit& limit) : limit_(limit), entered_(++limit.in_use_ <= limit.max_) {
      if (!entered_) --limit_.in_use_;
    }
    ~Slot() {
      if (entered_) --limit_.in_use_;
    }
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    bool entered() const { return entered_; }

   private:
    CallLimit& limit_;
    const bool entered_;
  };

  int max() const { return max_; }

 private:
  const int max_;
  std::atomic<int> in_use_{0};
};

}  // namespace pumatune::server

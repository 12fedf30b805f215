#include "server/jobs/run/attempt_records.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"

namespace pumatune::server {

std::vector<store::AttemptRow> AttemptRows(const std::vector<Attempt>& attempts) {
  std::vector<store::AttemptRow> rows;
  rows.reserve(attempts.size());
  for (const Attempt& a : attempts) {
    rows.push_back({a.job_id, a.task_id, a.attempt, a.worker_id, a.started, a.finished,
                    AttemptOutcomeName(a.outcome)});
  }
  return rows;
}

std::vector<v1::JobEvent> AttemptEvents(const std::vector<Attempt>& attempts) {
  struct Failures {
    std::string worker_id;
    AttemptOutcome outcome;
    int count = 0;
    std::string first;
  };
  std::vector<Failures> failures;
  for (const Attempt& a : attempts) {
    if (a.note.empty()) continue;
    auto it = failures.begin();
    while (it != failures.end() && (it->worker_id != a.worker_id || it->outcome != a.outcome)) ++it;
    if (it == failures.end()) {
      failures.push_back({a.worker_id, a.outcome, 0, a.note});
      it = failures.end() - 1;
    }
    ++it->count;
  }
  std::vector<v1::JobEvent> events;
  for (const Failures& f : failures) {
    const bool rejected = f.outcome == AttemptOutcome::kRejected;
    v1::JobEvent& event = events.emplace_back();
    event.set_kind(v1::JOB_EVENT_KIND_MESSAGE);
    event.set_message(absl::StrCat("worker ", f.worker_id, ": ", f.count,
                                   rejected ? " result" : " error", f.count == 1 ? "" : "s",
                                   rejected ? " rejected" : "",
                                   f.count == 1 ? ": " : ", the first: ", f.first));
  }
  return events;
}

std::vector<v1::JobEvent> MessageEvents(const std::vector<std::string>& notes) {
  std::vector<v1::JobEvent> events;
  for (const std::string& note : notes) {
    v1::JobEvent& event = events.emplace_back();
    event.set_kind(v1::JOB_EVENT_KIND_MESSAGE);
    event.set_message(note);
  }
  return events;
}

}  // namespace pumatune::server

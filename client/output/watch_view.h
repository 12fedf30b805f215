// What `pumatune watch` shows of a job while it runs. On a terminal, redrawn in place: a progress
// bar (generation g of G), the ETA from the times of the generations seen so far, and a table of
// each island's best, mean, worst and std after the last generation; for a path job the bar
// counts points, and the last waypoint's line replaces the table. Away from one: a line per
// generation (or point), StepLine. Infeasible fitness reads as such, "infeasible, violation 0.31"
// (client/output/fitness_text.h), in both.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pumatune/v1/coordinator.pb.h"
#include "pumatune/v1/job.pb.h"

namespace pumatune::cli {

class WatchView {
 public:
  // From the stream's snapshot.
  explicit WatchView(const v1::Job& snapshot);

  // Counts the evaluations of the generations committed up to the snapshot's, which the events
  // do not repeat, from the job's history (GetGenerations): for a watch that starts mid-job.
  void AddEarlierGenerations(const v1::GetGenerationsResponse& history);

  // Takes in an event. Returns a line to print above the view for a state transition or a
  // message, nullopt for a generation or a planned point.
  std::optional<std::string> Add(const v1::JobEvent& event);

  // The progress line, e.g.
  //   "job 7 RUNNING  [#########---------------------]  6/20  ETA 0:42"
  // or, during the hybrid polish that follows the islands,
  //   "job 7 RUNNING  [##############################]  20/20 + polish 3 (206 of 247 evaluations)"
  // then the island table, one string per line, without newlines.
  std::vector<std::string> Lines() const;

  // The last generation in one line, for a log:
  //   "job 7 generation 6/20  evaluations 84  best 0.0123  ETA 0:42"
  // with "best 0.0123 (feasible)" or "best infeasible, violation 0.31" for an MRAC tuning job;
  // in the hybrid polish
  //   "job 7 generation 20/20 + polish 3 (206 of 247 evaluations)  evaluations 4206  best ..."
  // (no ETA: the polish stops on its budget or its mesh). For a path job the last point's,
  //   "job 7 point 12/148: error 0.41 mm, KE 0.3 J, 30 generations  ETA 1:02".
  std::string StepLine() const;

  v1::JobState state() const { return state_; }
  const std::string& reason() const { return reason_; }

  // Seconds until the last generation at the pace of those seen, once two have been seen.
  std::optional<double> EtaSeconds() const;

 private:
  // `done` generations or points at the event's time.
  void Progress(uint32_t done, const v1::JobEvent& event);

  int64_t job_id_;
  bool path_;
  bool encoded_;  // fitness encodes a hard violation (EncodesViolation)
  uint32_t total_;
  v1::JobState state_;
  std::string reason_;
  std::optional<uint32_t> generation_;
  std::optional<uint32_t> snapshot_generation_;  // the last committed at the snapshot
  std::optional<uint32_t> polish_from_;          // the snapshot's Job.polish_from
  std::optional<double> best_;                   // over every committed generation
  uint64_t evaluations_ = 0;                     // of every committed generation
  v1::GenerationRecord last_;
  std::string last_waypoint_;  // the message of the last planned point
  // Generation and event time (s) of the first and the last generation event seen.
  std::optional<std::pair<uint32_t, double>> first_seen_, last_seen_;
};

// "1:05:09", "4:02", "0:07".
std::string FormatDuration(double seconds);

}  // namespace pumatune::cli

#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"
#include "pumatune/v1/job.pb.h"
#include "server/store/attempt_row.h"
#include "server/store/job_rows.h"
#include "server/store/sqlite/database.h"
#include "server/store/table_store.h"

namespace pumatune::store {

// The path-job half of the coordinator's SQLite history (SPEC 6; SCHEMA.md tables
// path_waypoints, path_generations, path_tracking, path_track): each planned waypoint with its
// point's GA history, and the flange path that the closed loop tracked along the waypoints. A
// path job's Job (JobStore::GetJob, ListJobs) carries the PathSummary read from these tables.
//
// A PathStore belongs to a JobStore (JobStore::paths()) and works on its connection under its
// mutex, through JobRows for the job rows it shares: the file keeps one connection and one writer
// (SPEC 7), and a path commit is one transaction with the job's events, evaluation attempts and
// updated_at, as a generation's is.
//
// Thread safety: every method may be called from any thread; the JobStore's mutex serialises
// them with the JobStore's own and those of its other sub-stores.
//
// Errors: as JobStore's. NOT_FOUND for an unknown job; a storage fault on a path write is
// UNAVAILABLE and makes the JobStore unwritable (JobStore::writable) as one on any write does.
class PathStore : private TableStore {
 public:
  PathStore(const PathStore&) = delete;
  PathStore& operator=(const PathStore&) = delete;

  // In one transaction: `waypoint` (its index must be the job's next: 0 for the start
  // configuration, then the last committed + 1; ALREADY_EXISTS, changing nothing, for one
  // committed before), the generations of its GA, `events` (numbered and stamped as stored) and
  // the evaluation attempts that served it. FAILED_PRECONDITION unless the job is RUNNING.
  absl::Status CommitWaypoint(int64_t job_id, const v1::Waypoint& waypoint,
                              absl::Span<const v1::PathPointGeneration> history,
                              absl::Span<v1::JobEvent> events,
                              absl::Span<const AttemptRow> attempts = {});
  // The committed waypoints, start configuration (index 0) first.
  absl::StatusOr<std::vector<v1::Waypoint>> GetWaypoints(int64_t job_id);
  // The GA history of `points`, by point then generation.
  absl::StatusOr<std::vector<v1::PathPointGeneration>> GetPointHistory(
      int64_t job_id, absl::Span<const uint32_t> points);
  // Replaces the job's tracked flange path, whether the closed loop diverged and where it stopped
  // (s), and stores `events`, in one transaction.
  absl::Status CommitTrack(int64_t job_id, absl::Span<const v1::TrackedSample> track, bool diverged,
                           double t_stop, absl::Span<v1::JobEvent> events);
  absl::StatusOr<std::vector<v1::TrackedSample>> GetTrack(int64_t job_id);

 private:
  friend class JobStore;  // which prepares and owns it, and reads the summary into its jobs

  PathStore(absl::Mutex* mu, sqlite::Database* db, JobRows* rows) : TableStore(mu, db, rows) {}

  // Prepares the path statements on the connection: once, by JobStore::Open, before any other
  // method is called.
  absl::Status Prepare();

  // Fills job.path from the path tables.
  absl::Status ReadSummary(v1::Job& job) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  // The bodies of the writes, which take the lock and pass their status to JobRows::Noted.
  absl::Status CommitWaypointLocked(int64_t job_id, const v1::Waypoint& waypoint,
                                    absl::Span<const v1::PathPointGeneration> history,
                                    absl::Span<v1::JobEvent> events,
                                    absl::Span<const AttemptRow> attempts)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Status CommitTrackLocked(int64_t job_id, absl::Span<const v1::TrackedSample> track,
                                 bool diverged, double t_stop, absl::Span<v1::JobEvent> events)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
};

}  // namespace pumatune::store

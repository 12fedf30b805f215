// PathStore (path_store.h): the path tables' statements, the waypoint and track commits, and
// the PathSummary of a path job.
#include "server/store/path_store.h"

#include <cmath>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "server/store/doubles_blob.h"
#include "server/store/sqlite/statement.h"
#include "server/store/sqlite/transaction.h"

namespace pumatune::store {
namespace {

using sqlite::Statement;

void ReadPoint(const Statement& row, int column, v1::Point3* p) {
  p->set_x(row.ColumnDouble(column));
  p->set_y(row.ColumnDouble(column + 1));
  p->set_z(row.ColumnDouble(column + 2));
}

// √(mean of squares) from SQL's AVG(x * x); 0 for no rows.
double Rms(const Statement& row, int column) {
  return row.ColumnIsNull(column) ? 0.0 : std::sqrt(row.ColumnDouble(column));
}

enum PathQuery : int {
  kLastWaypoint,
  kInsertWaypoint,
  kInsertPointGeneration,
  kSelectWaypoints,
  kSelectPointHistory,
  kDeleteTrack,
  kUpsertTracking,
  kInsertTrackSample,
  kSelectTrack,
  kWaypointSummary,
  kTrackSummary,
  kPathQueryCount,
};

}  // namespace

absl::Status PathStore::Prepare() {
  // In PathQuery order.
  const std::string sql[kPathQueryCount] = {
      // kLastWaypoint
      "SELECT MAX(point) FROM path_waypoints WHERE job_id = ?1",
      // kInsertWaypoint
      "INSERT INTO path_waypoints (job_id, point, target_x, target_y, target_z, theta, "
      "reached_x, reached_y, reached_z, position_error, kinetic_energy, max_torque_ratio, "
      "fitness, generations, evaluations, within_tolerance, wall_time_s) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17)",
      // kInsertPointGeneration
      "INSERT INTO path_generations (job_id, point, generation, best, mean, evaluations) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
      // kSelectWaypoints
      "SELECT point, target_x, target_y, target_z, theta, reached_x, reached_y, reached_z, "
      "position_error, kinetic_energy, max_torque_ratio, fitness, generations, evaluations, "
      "within_tolerance, wall_time_s FROM path_waypoints WHERE job_id = ?1 ORDER BY point",
      // kSelectPointHistory
      "SELECT point, generation, best, mean, evaluations FROM path_generations "
      "WHERE job_id = ?1 AND point = ?2 ORDER BY generation",
      // kDeleteTrack
      "DELETE FROM path_track WHERE job_id = ?1",
      // kUpsertTracking
      "INSERT OR REPLACE INTO path_tracking (job_id, diverged, t_stop) VALUES (?1, ?2, ?3)",
      // kInsertTrackSample
      "INSERT INTO path_track (job_id, sample, t, desired_x, desired_y, desired_z, actual_x, "
      "actual_y, actual_z, deviation) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
      // kSelectTrack
      "SELECT t, desired_x, desired_y, desired_z, actual_x, actual_y, actual_z, deviation "
      "FROM path_track WHERE job_id = ?1 ORDER BY sample",
      // kWaypointSummary: the start configuration (point 0) is not a planned point.
      "SELECT COUNT(*), COALESCE(SUM(within_tolerance = 0), 0), COALESCE(MAX(position_error), 0), "
      "AVG(position_error * position_error), COALESCE(SUM(wall_time_s), 0) "
      "FROM path_waypoints WHERE job_id = ?1 AND point > 0",
      // kTrackSummary
      "SELECT COUNT(*), COALESCE(MAX(deviation), 0), AVG(deviation * deviation), "
      "(SELECT diverged FROM path_tracking WHERE job_id = ?1), "
      "(SELECT t_stop FROM path_tracking WHERE job_id = ?1) "
      "FROM path_track WHERE job_id = ?1",
  };
  return PrepareStatements(sql);
}

absl::Status PathStore::CommitWaypoint(int64_t job_id, const v1::Waypoint& waypoint,
                                       absl::Span<const v1::PathPointGeneration> history,
                                       absl::Span<v1::JobEvent> events,
                                       absl::Span<const AttemptRow> attempts) {
  absl::MutexLock lock(mu_);
  return rows_->Noted(CommitWaypointLocked(job_id, waypoint, history, events, attempts));
}

absl::Status PathStore::CommitTrack(int64_t job_id, absl::Span<const v1::TrackedSample> track,
                                    bool diverged, double t_stop, absl::Span<v1::JobEvent> events) {
  absl::MutexLock lock(mu_);
  return rows_->Noted(CommitTrackLocked(job_id, track, diverged, t_stop, events));
}

absl::Status PathStore::CommitWaypointLocked(int64_t job_id, const v1::Waypoint& waypoint,
                                             absl::Span<const v1::PathPointGeneration> history,
                                             absl::Span<v1::JobEvent> events,
                                             absl::Span<const AttemptRow> attempts) {
  if (waypoint.theta_size() != 6) {
    return absl::InvalidArgumentError(
        absl::StrCat("waypoint.theta has 6 values, got ", waypoint.theta_size()));
  }
  for (size_t i = 0; i < history.size(); ++i) {
    if (history[i].point() != waypoint.index()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "history[", i, "].point must be ", waypoint.index(), ", got ", history[i].point()));
    }
  }
  absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(*db_);
  if (!transaction.ok()) return transaction.status();
  if (absl::Status s = rows_->CheckRunning(job_id); !s.ok()) return s;
  {
    Statement& last = statement(kLastWaypoint);
    Statement::Scope scope(last);
    absl::StatusOr<bool> row = last.Bind(1, job_id).Step();
    if (!row.ok()) return row.status();
    const int64_t next = last.ColumnIsNull(0) ? 0 : last.ColumnInt64(0) + 1;
    const int64_t index = waypoint.index();
    if (index < next) {
      return absl::AlreadyExistsError(
          absl::StrCat("job ", job_id, " has waypoint ", index, " committed already"));
    }
    if (index > next) {
      return absl::FailedPreconditionError(
          absl::StrCat("job ", job_id, " commits waypoint ", next, " next, got ", index));
    }
  }
  {
    Statement& insert = statement(kInsertWaypoint);
    Statement::Scope scope(insert);
    const v1::Point3& p = waypoint.target();
    const v1::Point3& r = waypoint.reached();
    if (absl::Status status = insert.Bind(1, job_id)
                                  .Bind(2, static_cast<int64_t>(waypoint.index()))
                                  .Bind(3, p.x())
                                  .Bind(4, p.y())
                                  .Bind(5, p.z())
                                  .BindBlob(6, EncodeDoubles(waypoint.theta()))
                                  .Bind(7, r.x())
                                  .Bind(8, r.y())
                                  .Bind(9, r.z())
                                  .Bind(10, waypoint.position_error_m())
                                  .Bind(11, waypoint.kinetic_energy())
                                  .Bind(12, waypoint.max_torque_ratio())
                                  .Bind(13, waypoint.fitness())
                                  .Bind(14, static_cast<int64_t>(waypoint.generations()))
                                  .Bind(15, static_cast<int64_t>(waypoint.evaluations()))
                                  .Bind(16, static_cast<int64_t>(waypoint.within_tolerance()))
                                  .Bind(17, waypoint.wall_time_s())
                                  .Run();
        !status.ok()) {
      return status;
    }
  }
  for (const v1::PathPointGeneration& g : history) {
    Statement& insert = statement(kInsertPointGeneration);
    Statement::Scope scope(insert);
    if (absl::Status status = insert.Bind(1, job_id)
                                  .Bind(2, static_cast<int64_t>(g.point()))
                                  .Bind(3, static_cast<int64_t>(g.generation()))
                                  .Bind(4, g.best())
                                  .Bind(5, g.mean())
                                  .Bind(6, static_cast<int64_t>(g.evaluations()))
                                  .Run();
        !status.ok()) {
      return status;
    }
  }
  if (absl::Status status = rows_->EndCommit(job_id, events, attempts); !status.ok()) return status;
  return transaction->Commit();
}

absl::StatusOr<std::vector<v1::Waypoint>> PathStore::GetWaypoints(int64_t job_id) {
  absl::MutexLock lock(mu_);
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  Statement& select = statement(kSelectWaypoints);
  Statement::Scope scope(select);
  select.Bind(1, job_id);
  std::vector<v1::Waypoint> waypoints;
  while (true) {
    absl::StatusOr<bool> row = select.Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    v1::Waypoint& w = waypoints.emplace_back();
    w.set_index(static_cast<uint32_t>(select.ColumnInt64(0)));
    ReadPoint(select, 1, w.mutable_target());
    absl::StatusOr<std::vector<double>> theta = DecodeDoubles(select.ColumnBlob(4));
    if (!theta.ok()) return theta.status();
    w.mutable_theta()->Assign(theta->begin(), theta->end());
    ReadPoint(select, 5, w.mutable_reached());
    w.set_position_error_m(select.ColumnDouble(8));
    w.set_kinetic_energy(select.ColumnDouble(9));
    w.set_max_torque_ratio(select.ColumnDouble(10));
    w.set_fitness(select.ColumnDouble(11));
    w.set_generations(static_cast<uint32_t>(select.ColumnInt64(12)));
    w.set_evaluations(static_cast<uint32_t>(select.ColumnInt64(13)));
    w.set_within_tolerance(select.ColumnInt64(14) != 0);
    w.set_wall_time_s(select.ColumnDouble(15));
  }
  return waypoints;
}

absl::StatusOr<std::vector<v1::PathPointGeneration>> PathStore::GetPointHistory(
    int64_t job_id, absl::Span<const uint32_t> points) {
  absl::MutexLock lock(mu_);
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  std::vector<v1::PathPointGeneration> history;
  for (uint32_t point : points) {
    Statement& select = statement(kSelectPointHistory);
    Statement::Scope scope(select);
    select.Bind(1, job_id).Bind(2, static_cast<int64_t>(point));
    while (true) {
      absl::StatusOr<bool> row = select.Step();
      if (!row.ok()) return row.status();
      if (!*row) break;
      v1::PathPointGeneration& g = history.emplace_back();
      g.set_point(static_cast<uint32_t>(select.ColumnInt64(0)));
      g.set_generation(static_cast<uint32_t>(select.ColumnInt64(1)));
      g.set_best(select.ColumnDouble(2));
      g.set_mean(select.ColumnDouble(3));
      g.set_evaluations(static_cast<uint32_t>(select.ColumnInt64(4)));
    }
  }
  return history;
}

absl::Status PathStore::CommitTrackLocked(int64_t job_id, absl::Span<const v1::TrackedSample> track,
                                          bool diverged, double t_stop,
                                          absl::Span<v1::JobEvent> events) {
  absl::StatusOr<sqlite::Transaction> transaction = sqlite::Transaction::Begin(*db_);
  if (!transaction.ok()) return transaction.status();
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  {
    Statement& clear = statement(kDeleteTrack);
    Statement::Scope scope(clear);
    if (absl::Status status = clear.Bind(1, job_id).Run(); !status.ok()) return status;
  }
  {
    Statement& upsert = statement(kUpsertTracking);
    Statement::Scope scope(upsert);
    if (absl::Status status =
            upsert.Bind(1, job_id).Bind(2, static_cast<int64_t>(diverged)).Bind(3, t_stop).Run();
        !status.ok()) {
      return status;
    }
  }
  for (size_t i = 0; i < track.size(); ++i) {
    const v1::TrackedSample& s = track[i];
    Statement& insert = statement(kInsertTrackSample);
    Statement::Scope scope(insert);
    if (absl::Status status = insert.Bind(1, job_id)
                                  .Bind(2, static_cast<int64_t>(i))
                                  .Bind(3, s.t())
                                  .Bind(4, s.desired().x())
                                  .Bind(5, s.desired().y())
                                  .Bind(6, s.desired().z())
                                  .Bind(7, s.actual().x())
                                  .Bind(8, s.actual().y())
                                  .Bind(9, s.actual().z())
                                  .Bind(10, s.deviation_m())
                                  .Run();
        !status.ok()) {
      return status;
    }
  }
  if (absl::Status status = rows_->EndCommit(job_id, events, {}); !status.ok()) return status;
  return transaction->Commit();
}

absl::StatusOr<std::vector<v1::TrackedSample>> PathStore::GetTrack(int64_t job_id) {
  absl::MutexLock lock(mu_);
  if (absl::Status s = rows_->CheckExists(job_id); !s.ok()) return s;
  Statement& select = statement(kSelectTrack);
  Statement::Scope scope(select);
  select.Bind(1, job_id);
  std::vector<v1::TrackedSample> track;
  while (true) {
    absl::StatusOr<bool> row = select.Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    v1::TrackedSample& s = track.emplace_back();
    s.set_t(select.ColumnDouble(0));
    ReadPoint(select, 1, s.mutable_desired());
    ReadPoint(select, 4, s.mutable_actual());
    s.set_deviation_m(select.ColumnDouble(7));
  }
  return track;
}

absl::Status PathStore::ReadSummary(v1::Job& job) {
  const v1::PathPlanning& path = job.spec().path();
  v1::PathSummary* summary = job.mutable_path();
  summary->set_points(path.waypoints_size() > 0 ? path.waypoints_size() : path.points());
  {
    Statement& select = statement(kWaypointSummary);
    Statement::Scope scope(select);
    absl::StatusOr<bool> row = select.Bind(1, job.id()).Step();
    if (!row.ok()) return row.status();
    summary->set_planned(static_cast<uint32_t>(select.ColumnInt64(0)));
    summary->set_outside_tolerance(static_cast<uint32_t>(select.ColumnInt64(1)));
    summary->set_max_position_error_m(select.ColumnDouble(2));
    summary->set_rms_position_error_m(Rms(select, 3));
    summary->set_planning_time_s(select.ColumnDouble(4));
  }
  Statement& select = statement(kTrackSummary);
  Statement::Scope scope(select);
  absl::StatusOr<bool> row = select.Bind(1, job.id()).Step();
  if (!row.ok()) return row.status();
  summary->set_tracked(select.ColumnInt64(0) > 0);
  summary->set_max_deviation_m(select.ColumnDouble(1));
  summary->set_rms_deviation_m(Rms(select, 2));
  summary->set_diverged(!select.ColumnIsNull(3) && select.ColumnInt64(3) != 0);
  summary->set_tracked_s(select.ColumnIsNull(4) ? 0.0 : select.ColumnDouble(4));
  return absl::OkStatus();
}

}  // namespace pumatune::store

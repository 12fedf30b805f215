// The prepared statements of JobStore's path-job half (path_records.cc), indexed by PathQuery.
#pragma once

#include <vector>

#include "server/store/job_store.h"
#include "server/store/sqlite/statement.h"

namespace pumatune::store {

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

struct JobStore::PathStatements {
  std::vector<sqlite::Statement> prepared;
  sqlite::Statement& operator[](PathQuery query) { return prepared[query]; }
};

}  // namespace pumatune::store

// Watching a job to its end over Coordinator.WatchJob, for `pumatune watch` and
// `pumatune submit --watch`.
#pragma once

#include <cstdint>
#include <ostream>

#include "absl/status/status.h"
#include "client/rpc/coordinator_client.h"

namespace pumatune::cli {

enum class WatchOutput {
  kLive,   // A terminal: the view redrawn in place, state lines and messages above it.
  kLines,  // Plain lines: the progress line of the snapshot, then one line per generation or
           // planned point (WatchView::StepLine), state transitions and messages.
  kJson,   // One JSON object per stream message: {"snapshot": Job} or {"event": JobEvent}.
};

// Reads the stream until the job ends (the stream has no deadline; interrupting the process
// ends it). OK if the job SUCCEEDED; otherwise an error naming its final state and reason, or
// the call's error as Connection::Error gives it.
absl::Status WatchJobToEnd(const CoordinatorClient& client, int64_t job_id, WatchOutput output,
                           std::ostream& out);

// kJson if `json`, else kLive when stdout is a terminal and kLines when it is not.
WatchOutput ChooseWatchOutput(bool json);

}  // namespace pumatune::cli

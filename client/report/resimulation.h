// Re-simulating a job's best gains, for the report's figures: on the coordinator (TraceGenome,
// which runs only the job's own scenarios) or in process with the same worker/sim library. The
// simulation is deterministic, so both give the same rows, J and diagnostics.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/rpc/coordinator_client.h"
#include "pumatune/v1/ga.pb.h"
#include "worker/control/gains.h"
#include "worker/robot/model.h"
#include "worker/sim/scenario.h"
#include "worker/sim/simulator.h"
#include "worker/sim/trace.h"

namespace pumatune::cli::report {

// Every sample is kept, at the scenario's sample period dt (1 ms by default): up to kMaxRows
// rows from the coordinator (what one TraceGenome reply holds; it would thin out more), up to
// kMaxLocalRows in process (200 s at 1 ms, about 110 MB); Trace::cut says when that cap ended it.
inline constexpr uint32_t kStride = 1;
inline constexpr size_t kMaxRows = 5800;
inline constexpr size_t kMaxLocalRows = 200000;

// Whether TraceGenome returns every sample of `scenario`.
bool FitsOneReply(const sim::Scenario& scenario);

// Columns of a trace row, as TraceGenome and sim::CsvTraceWriter order them (sim/trace.h).
using sim::trace_column::kQ;
using sim::trace_column::kQd;
using sim::trace_column::kT;
using sim::trace_column::kTau;
using sim::trace_column::kTauCmd;
using sim::trace_column::kThetaD;
using sim::trace_column::kXm;

struct Trace {
  std::vector<std::vector<double>> rows;  // t, theta_d1..6, xm1..6, q1..6, qd1..6, tau_cmd1..6,
                                          // tau1..6, then the adapted gain diagonals
  bool cut = false;                       // rows stop at kMaxLocalRows before the run's end
  double J = 0;                           // of this scenario alone
  sim::Diagnostics diagnostics;           // over every integration step; wall_time left 0
};

// In process.
absl::StatusOr<Trace> SimulateLocally(const robot::Model& model, const sim::Scenario& scenario,
                                      const control::MracGains& gains,
                                      const sim::SimOptions& options);

// On the coordinator: TraceGenome of `genome` (problem units) on the job's scenario `scenario`
// and its first plant; its diagnostics are those the worker stored with `best` for run `run`
// (the layout of sim::DiagnosticNames), as TraceGenome returns none.
absl::StatusOr<Trace> TraceOnCoordinator(const CoordinatorClient& client, int64_t job_id,
                                         const std::vector<double>& genome,
                                         const std::string& scenario, int run,
                                         const v1::Individual& best);

}  // namespace pumatune::cli::report

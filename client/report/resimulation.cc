#include "client/report/resimulation.h"

#include "absl/strings/str_cat.h"
#include "pumatune/v1/coordinator.grpc.pb.h"
#include "worker/sim/trace.h"
#include "worker/sim/tuning.h"

namespace pumatune::cli::report {
namespace {

// The rows TraceGenome returns, from a simulation in process.
class RowCollector final : public sim::TraceSink {
 public:
  RowCollector(std::vector<std::vector<double>>* rows, bool* cut) : rows_(rows), cut_(cut) {}
  void Record(const sim::TraceRow& row) override {
    if (count_++ % kStride != 0) return;
    if (rows_->size() >= kMaxLocalRows) {
      *cut_ = true;
      return;
    }
    const std::array<double, sim::kTraceColumns> values = sim::TraceValues(row);
    rows_->emplace_back(values.begin(), values.end());
  }

 private:
  std::vector<std::vector<double>>* rows_;
  bool* cut_;
  uint64_t count_ = 0;
};

// Run `run`'s block of a stored diagnostics vector (sim/tuning.h).
absl::StatusOr<sim::Diagnostics> StoredDiagnostics(const v1::Individual& best, int run) {
  const int start = run * sim::kDiagnosticsPerRun;
  if (best.diagnostics_size() < start + sim::kDiagnosticsPerRun) {
    return absl::FailedPreconditionError(absl::StrCat("the best individual has ",
                                                      best.diagnostics_size(),
                                                      " diagnostics, too few for run ", run + 1));
  }
  const auto at = [&](int k) { return best.diagnostics(start + k); };
  sim::Diagnostics d;
  d.diverged = at(1) != 0;
  d.stiff = at(2) != 0;
  d.t_stop = at(3);
  d.solver.steps_accepted = static_cast<long>(at(4));
  d.solver.steps_rejected = static_cast<long>(at(5));
  d.solver.min_step = at(6);
  d.effort = at(7);
  d.torque_rate = at(8);
  d.saturation_time = at(9);
  sim::Vector6* fields[sim::kJointFields] = {&d.rms_error,  &d.max_error, &d.settling_time,
                                             &d.overshoot,  &d.max_tau,   &d.saturation_fraction,
                                             &d.final_error};
  for (int f = 0; f < sim::kJointFields; ++f) {
    for (int i = 0; i < robot::kDof; ++i) {
      (*fields[f])[i] = at(sim::kScenarioFields + f * robot::kDof + i);
    }
  }
  return d;
}

}  // namespace

bool FitsOneReply(const sim::Scenario& scenario) {
  return scenario.duration / scenario.dt + 1 <= static_cast<double>(kMaxRows);
}

absl::StatusOr<Trace> SimulateLocally(const robot::Model& model, const sim::Scenario& scenario,
                                      const control::MracGains& gains,
                                      const sim::SimOptions& options) {
  Trace trace;
  RowCollector rows(&trace.rows, &trace.cut);
  absl::StatusOr<sim::SimResult> result = sim::Simulate(model, scenario, gains, options, &rows);
  if (!result.ok()) return result.status();
  trace.J = result->J;
  trace.diagnostics = result->diagnostics;
  trace.diagnostics.wall_time = 0;
  return trace;
}

absl::StatusOr<Trace> TraceOnCoordinator(const Connection& connection, int64_t job_id,
                                         const std::vector<double>& genome,
                                         const std::string& scenario, int run,
                                         const v1::Individual& best) {
  absl::StatusOr<sim::Diagnostics> diagnostics = StoredDiagnostics(best, run);
  if (!diagnostics.ok()) return diagnostics.status();
  v1::TraceGenomeRequest request;
  request.set_job_id(job_id);
  for (double gene : genome) request.add_genome(gene);
  request.set_scenario(scenario);
  request.set_stride(kStride);
  v1::TraceGenomeResponse response;
  const grpc::Status status =
      v1::Coordinator::NewStub(connection.channel())
          ->TraceGenome(connection.UnaryContext().get(), request, &response);
  if (!status.ok()) return connection.Error(status, std::to_string(job_id));
  Trace trace;
  trace.J = response.fitness();
  trace.diagnostics = *diagnostics;
  for (const v1::TraceRow& row : response.rows()) {
    trace.rows.emplace_back(row.values().begin(), row.values().end());
  }
  return trace;
}

}  // namespace pumatune::cli::report

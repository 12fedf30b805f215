#include "client/report/resimulation.h"

#include "absl/strings/str_cat.h"
#include "worker/sim/diagnostics_layout.h"
#include "worker/sim/trace.h"

namespace pumatune::cli::report {
namespace {

// The rows TraceGenome returns, from a simulation in process.
class RowCollector final : public sim::SampledRows {
 public:
  explicit RowCollector(std::vector<std::vector<double>>* rows)
      : SampledRows(kStride, kMaxLocalRows), rows_(rows) {}

 private:
  void Append(const std::array<double, sim::kTraceColumns>& values) override {
    rows_->emplace_back(values.begin(), values.end());
  }
  std::vector<std::vector<double>>* rows_;
};

// Run `run`'s block of a stored diagnostics vector (sim/diagnostics_layout.h).
absl::StatusOr<sim::Diagnostics> StoredDiagnostics(const v1::Individual& best, int run) {
  const int start = run * sim::kDiagnosticsPerRun;
  if (best.diagnostics_size() < start + sim::kDiagnosticsPerRun) {
    return absl::FailedPreconditionError(absl::StrCat("the best individual has ",
                                                      best.diagnostics_size(),
                                                      " diagnostics, too few for run ", run + 1));
  }
  return sim::DecodeRunDiagnostics(
      absl::MakeConstSpan(best.diagnostics().data() + start, sim::kDiagnosticsPerRun));
}

}  // namespace

bool FitsOneReply(const sim::Scenario& scenario) {
  return scenario.duration / scenario.dt + 1 <= static_cast<double>(kMaxRows);
}

absl::StatusOr<Trace> SimulateLocally(const robot::Model& model, const sim::Scenario& scenario,
                                      const control::MracGains& gains,
                                      const sim::SimOptions& options) {
  Trace trace;
  RowCollector rows(&trace.rows);
  absl::StatusOr<sim::SimResult> result = sim::Simulate(model, scenario, gains, options, &rows);
  if (!result.ok()) return result.status();
  trace.cut = rows.cut();
  trace.J = result->J;
  trace.diagnostics = result->diagnostics;
  trace.diagnostics.wall_time = 0;
  return trace;
}

absl::StatusOr<Trace> TraceOnCoordinator(const CoordinatorClient& client, int64_t job_id,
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
  const absl::StatusOr<v1::TraceGenomeResponse> called = client.TraceGenome(request);
  if (!called.ok()) return client.connection().Error(called.status(), std::to_string(job_id));
  const v1::TraceGenomeResponse& response = *called;
  Trace trace;
  trace.J = response.fitness();
  trace.diagnostics = *diagnostics;
  for (const v1::TraceRow& row : response.rows()) {
    trace.rows.emplace_back(row.values().begin(), row.values().end());
  }
  return trace;
}

}  // namespace pumatune::cli::report

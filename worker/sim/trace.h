// Traces of a simulation at its sample period, and a CSV writer for them.
#pragma once

#include <array>
#include <fstream>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "worker/sim/closed_loop.h"

namespace pumatune::sim {

struct TraceRow {
  double t;  // s
  Vector6 xm, q, qd;
  Signals signals;
};

// A row's values in the column order of CsvTraceWriter::Header(): t, θd1..6, xm1..6, q1..6,
// qd1..6, tau_cmd1..6, tau1..6, then the adapted gains' diagonals.
inline constexpr int kTraceColumns = 1 + 6 * robot::kDof + control::kGainCount * robot::kDof;
std::array<double, kTraceColumns> TraceValues(const TraceRow& row);

// One step the solver tried, for traces of its own steps.
struct SolverStep {
  double t;      // start, s
  double h;      // size, s
  double error;  // dopri5's error norm (accepted when ≤ 1); 0 for RK4
  bool accepted;
};

class TraceSink {
 public:
  virtual ~TraceSink() = default;
  // The signals at each sample time, every dt.
  virtual void Record(const TraceRow& row) = 0;
  // Each step the solver tried, when the sink wants them.
  virtual void RecordStep(const SolverStep&) {}
};

// Writes one line per sample: t, θd1..6, xm1..6, q1..6, qd1..6, tau_cmd1..6, tau1..6,
// then the diagonals Kp1..6, Kv1..6, Mp1..6, Mv1..6, Ma1..6 of the adapted gains.
class CsvTraceWriter final : public TraceSink {
 public:
  static absl::StatusOr<std::unique_ptr<CsvTraceWriter>> Open(const std::string& path);
  void Record(const TraceRow& row) override;
  // Flushes and reports any write error.
  absl::Status Close();

  static std::string Header();

 private:
  explicit CsvTraceWriter(const std::string& path);
  std::string path_;
  std::ofstream out_;
};

}  // namespace pumatune::sim

// Traces of a simulation at its sample period, and a CSV writer for them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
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

// The columns of a row's values (TraceValues, CsvTraceWriter::Header(), TraceGenome's rows): t,
// θd1..6, xm1..6, q1..6, qd1..6, tau_cmd1..6, tau1..6, then the adapted gains' diagonals; each
// constant is the column of its signal's joint 1.
namespace trace_column {
inline constexpr int kT = 0;
inline constexpr int kThetaD = 1;
inline constexpr int kXm = kThetaD + robot::kDof;
inline constexpr int kQ = kXm + robot::kDof;
inline constexpr int kQd = kQ + robot::kDof;
inline constexpr int kTauCmd = kQd + robot::kDof;
inline constexpr int kTau = kTauCmd + robot::kDof;
inline constexpr int kGains = kTau + robot::kDof;  // control::kGainNames order
}  // namespace trace_column
inline constexpr int kTraceColumns = trace_column::kGains + control::kGainCount * robot::kDof;

// A row's values in the column order above.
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

// Keeps every stride-th sample's TraceValues, at most max_rows of them; cut() tells that a kept
// sample came after those and was dropped. The rows go to Append.
class SampledRows : public TraceSink {
 public:
  SampledRows(uint32_t stride, size_t max_rows) : stride_(stride), max_rows_(max_rows) {}
  void Record(const TraceRow& row) final;
  bool cut() const { return cut_; }

 protected:
  virtual void Append(const std::array<double, kTraceColumns>& values) = 0;

 private:
  const uint32_t stride_;
  const size_t max_rows_;
  uint64_t samples_ = 0;
  size_t rows_ = 0;
  bool cut_ = false;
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

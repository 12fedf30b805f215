#include "worker/sim/trace.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "absl/strings/str_cat.h"

namespace pumatune::sim {
namespace {

void AppendColumns(std::string& line, const char* name) {
  for (int i = 1; i <= robot::kDof; ++i) absl::StrAppend(&line, ",", name, i);
}

}  // namespace

std::array<double, kTraceColumns> TraceValues(const TraceRow& row) {
  namespace c = trace_column;
  std::array<double, kTraceColumns> values;
  const auto put = [&values](int column, const Vector6& v) {
    std::copy(v.begin(), v.end(), values.begin() + column);
  };
  values[c::kT] = row.t;
  put(c::kThetaD, row.signals.desired.theta);
  put(c::kXm, row.xm);
  put(c::kQ, row.q);
  put(c::kQd, row.qd);
  put(c::kTauCmd, row.signals.tau_cmd);
  put(c::kTau, row.signals.tau);
  for (int g = 0; g < control::kGainCount; ++g) {
    put(c::kGains + g * robot::kDof, row.signals.gain_diag[g]);
  }
  return values;
}

void SampledRows::Record(const TraceRow& row) {
  if (samples_++ % stride_ != 0) return;
  if (rows_ >= max_rows_) {
    cut_ = true;
    return;
  }
  ++rows_;
  Append(TraceValues(row));
}

std::string CsvTraceWriter::Header() {
  std::string line = "t";
  for (const char* name : {"theta_d", "xm", "q", "qd", "tau_cmd", "tau"}) AppendColumns(line, name);
  for (const char* name : control::kGainNames) AppendColumns(line, name);
  return line;
}

CsvTraceWriter::CsvTraceWriter(const std::string& path) : path_(path), out_(path) {}

absl::StatusOr<std::unique_ptr<CsvTraceWriter>> CsvTraceWriter::Open(const std::string& path) {
  std::unique_ptr<CsvTraceWriter> writer(new CsvTraceWriter(path));
  if (!writer->out_) {
    return absl::InvalidArgumentError(absl::StrCat("trace: cannot write '", path, "'"));
  }
  writer->out_ << Header() << '\n';
  return writer;
}

void CsvTraceWriter::Record(const TraceRow& row) {
  char buffer[32];
  std::string line;
  for (double value : TraceValues(row)) {
    std::snprintf(buffer, sizeof buffer, line.empty() ? "%.17g" : ",%.17g", value);
    line += buffer;
  }
  out_ << line << '\n';
}

absl::Status CsvTraceWriter::Close() {
  out_.flush();
  if (!out_) return absl::InternalError(absl::StrCat("trace: error writing '", path_, "'"));
  out_.close();
  return absl::OkStatus();
}

}  // namespace pumatune::sim

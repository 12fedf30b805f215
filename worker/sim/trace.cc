#include "worker/sim/trace.h"

#include <cstdio>
#include <memory>

#include "absl/strings/str_cat.h"

namespace pumatune::sim {
namespace {

void AppendColumns(std::string& line, const char* name) {
  for (int i = 1; i <= robot::kDof; ++i) absl::StrAppend(&line, ",", name, i);
}

void AppendValues(std::string& line, const Vector6& v) {
  char buffer[32];
  for (int i = 0; i < robot::kDof; ++i) {
    std::snprintf(buffer, sizeof buffer, ",%.17g", v[i]);
    line += buffer;
  }
}

}  // namespace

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
  std::snprintf(buffer, sizeof buffer, "%.17g", row.t);
  std::string line = buffer;
  AppendValues(line, row.signals.desired.theta);
  AppendValues(line, row.xm);
  AppendValues(line, row.q);
  AppendValues(line, row.qd);
  AppendValues(line, row.signals.tau_cmd);
  AppendValues(line, row.signals.tau);
  for (const Vector6& g : row.signals.gain_diag) AppendValues(line, g);
  out_ << line << '\n';
}

absl::Status CsvTraceWriter::Close() {
  out_.flush();
  if (!out_) return absl::InternalError(absl::StrCat("trace: error writing '", path_, "'"));
  out_.close();
  return absl::OkStatus();
}

}  // namespace pumatune::sim

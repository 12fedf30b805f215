#include "client/trajectory_file.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"

namespace pumatune::cli {
namespace {

constexpr int kFields = 1 + robot::kDof;  // t, q1..q6

std::string FieldName(int field) { return field == 0 ? "t" : absl::StrCat("q", field); }

}  // namespace

absl::StatusOr<TrajectorySamples> ParseTrajectoryCsv(const std::string& source,
                                                     const std::string& text) {
  TrajectorySamples samples;
  bool header_seen = false;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty()) continue;
    const std::vector<absl::string_view> fields = absl::StrSplit(line, ',');
    auto error = [&](const std::string& problem) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s line %d: %s", source, line_number, problem));
    };
    if (fields.size() != kFields) {
      return error(absl::StrFormat("expected %d comma-separated fields (t,q1,...,q6), got %d",
                                   kFields, fields.size()));
    }
    double value[kFields];
    int parsed = 0;
    for (int f = 0; f < kFields; ++f) {
      const absl::string_view field = absl::StripAsciiWhitespace(fields[f]);
      if (absl::SimpleAtod(field, &value[f]) && std::isfinite(value[f])) {
        ++parsed;
      } else if (header_seen) {
        return error(absl::StrFormat("field %s: '%s' is not a finite number", FieldName(f), field));
      }
    }
    if (!header_seen) {
      if (parsed == kFields) return error("expected a header line (t,q1,...,q6), got numbers");
      header_seen = true;
      continue;
    }
    if (!samples.t.empty() && !(value[0] > samples.t.back())) {
      return error(absl::StrFormat("field t: times must increase strictly, got %g after %g",
                                   value[0], samples.t.back()));
    }
    samples.t.push_back(value[0]);
    samples.q.push_back(Eigen::Map<const robot::Vector6>(value + 1));
  }
  if (samples.t.size() < 2) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: needs a header line and at least 2 samples, got %d", source, samples.t.size()));
  }
  return samples;
}

absl::StatusOr<TrajectorySamples> ReadTrajectoryCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    return absl::InvalidArgumentError(
        absl::StrCat("trajectory '", path, "': cannot read (", std::strerror(errno), ")"));
  }
  std::stringstream text;
  text << in.rdbuf();
  return ParseTrajectoryCsv(path, text.str());
}

}  // namespace pumatune::cli

#include "client/files/trajectory_file.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/files/number_csv.h"
#include "client/files/text_file.h"

namespace pumatune::cli {

absl::StatusOr<TrajectorySamples> ParseTrajectoryCsv(const std::string& source,
                                                     const std::string& text) {
  const std::vector<std::string> fields = {"t", "q1", "q2", "q3", "q4", "q5", "q6"};
  absl::StatusOr<std::vector<NumberRow>> rows = ParseNumberCsv(source, text, fields);
  if (!rows.ok()) return rows.status();
  TrajectorySamples samples;
  for (const NumberRow& row : *rows) {
    const double t = row.values[0];
    if (!samples.t.empty() && !(t > samples.t.back())) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s line %d: field t: times must increase strictly, got %g after %g",
                          source, row.line, t, samples.t.back()));
    }
    samples.t.push_back(t);
    samples.q.push_back(Eigen::Map<const robot::Vector6>(row.values.data() + 1));
  }
  if (samples.t.size() < 2) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: needs a header line and at least 2 samples, got %d", source, samples.t.size()));
  }
  return samples;
}

absl::StatusOr<TrajectorySamples> ReadTrajectoryCsv(const std::string& path) {
  absl::StatusOr<std::string> text = ReadTextFile(path, "trajectory");
  if (!text.ok()) return text.status();
  return ParseTrajectoryCsv(path, *text);
}

}  // namespace pumatune::cli

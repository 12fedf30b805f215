#include "client/files/job_file.h"

#include <google/protobuf/util/json_util.h>

#include "absl/strings/str_cat.h"
#include "client/files/text_file.h"
#include "nlohmann/json.hpp"

namespace pumatune::cli {

absl::StatusOr<v1::JobSpec> JobSpecFromJson(const std::string& text) {
  // nlohmann first, for the line and column of a syntax error; protobuf's parser shows only a
  // caret under an excerpt.
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    return absl::InvalidArgumentError(absl::StrCat("malformed JSON: ", e.what()));
  }
  if (!document.is_object()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "expected a JSON object (a JobSpec) at the top level, got ", document.type_name()));
  }
  v1::JobSpec spec;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &spec);
  if (!status.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("not a JobSpec: ", std::string(status.message())));
  }
  return spec;
}

absl::StatusOr<v1::JobSpec> ReadJobFile(const std::string& path) {
  const absl::StatusOr<std::string> text = ReadTextFile(path, "job file");
  if (!text.ok()) return text.status();
  absl::StatusOr<v1::JobSpec> spec = JobSpecFromJson(*text);
  if (!spec.ok()) return FileError(path, "job file", spec.status().message());
  return spec;
}

}  // namespace pumatune::cli

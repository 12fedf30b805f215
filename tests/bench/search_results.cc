#include "tests/bench/search_results.h"

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "client/files/text_file.h"

namespace pumatune::bench {
namespace {

// What the file errors call a results file.
constexpr absl::string_view kResultsFile = "results file";

// The field `name` of `run`, checked by `ok`, which `expected` describes.
absl::StatusOr<nlohmann::json> Field(const nlohmann::json& run, const char* name,
                                     bool (nlohmann::json::*ok)() const noexcept,
                                     absl::string_view expected) {
  const auto field = run.find(name);
  if (field == run.end()) return absl::InvalidArgumentError(absl::StrCat(name, ": missing"));
  if (!((*field).*ok)()) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": expected ", expected, ", got ", field->type_name()));
  }
  return *field;
}

// A run from its object `j`; errors start with the field's name.
absl::StatusOr<RecordedRun> RunFromJson(const nlohmann::json& j) {
  RecordedRun r;
  absl::StatusOr<nlohmann::json> f = Field(j, "objective", &nlohmann::json::is_string, "a string");
  if (!f.ok()) return f.status();
  r.objective = f->get<std::string>();

  f = Field(j, "algorithm", &nlohmann::json::is_string, "a string");
  if (!f.ok()) return f.status();
  const std::string name = f->get<std::string>();
  for (const SearchAlgorithm& a : SearchAlgorithms()) {
    if (a.name == name) r.algorithm = &a;
  }
  if (r.algorithm == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("algorithm: unknown, '", name, "'"));
  }
  f = Field(j, "family", &nlohmann::json::is_string, "a string");
  if (!f.ok()) return f.status();
  if (f->get<std::string>() != FamilyName(r.algorithm->family)) {
    return absl::InvalidArgumentError(absl::StrCat("family: '", f->get<std::string>(), "', but ",
                                                   name, " is ", FamilyName(r.algorithm->family)));
  }

  f = Field(j, "budget", &nlohmann::json::is_number_integer, "an integer");
  if (!f.ok()) return f.status();
  r.budget = f->get<int64_t>();
  if (r.budget < 1) return absl::InvalidArgumentError("budget: below 1");
  f = Field(j, "seed", &nlohmann::json::is_number_integer, "an integer");
  if (!f.ok()) return f.status();
  if (f->get<int64_t>() < 1 || f->get<int64_t>() > 1'000'000'000) {
    return absl::InvalidArgumentError("seed: outside 1..1e9");
  }
  r.seed = f->get<int>();
  f = Field(j, "evaluations", &nlohmann::json::is_number_integer, "an integer");
  if (!f.ok()) return f.status();
  r.run.evaluations = f->get<int64_t>();
  if (r.run.evaluations < 0 || r.run.evaluations > r.budget) {
    return absl::InvalidArgumentError("evaluations: outside 0..budget");
  }
  // A best of +inf or NaN would have been written as null; JSON has no other way to say it.
  f = Field(j, "best", &nlohmann::json::is_number, "a number");
  if (!f.ok()) return f.status();
  r.run.best = f->get<double>();
  f = Field(j, "cpu_s", &nlohmann::json::is_number, "a number");
  if (!f.ok()) return f.status();
  r.run.cpu_s = f->get<double>();
  f = Field(j, "wall_s", &nlohmann::json::is_number, "a number");
  if (!f.ok()) return f.status();
  r.run.wall_s = f->get<double>();
  if (!(r.run.cpu_s >= 0) || !(r.run.wall_s >= 0)) {
    return absl::InvalidArgumentError("cpu_s, wall_s: expected seconds >= 0");
  }
  return r;
}

}  // namespace

nlohmann::ordered_json RunJson(const RecordedRun& r) {
  return {{"objective", r.objective},
          {"budget", r.budget},
          {"algorithm", r.algorithm->name},
          {"family", FamilyName(r.algorithm->family)},
          {"seed", r.seed},
          {"best", r.run.best},
          {"evaluations", r.run.evaluations},
          {"cpu_s", r.run.cpu_s},
          {"wall_s", r.run.wall_s}};
}

absl::StatusOr<std::vector<RecordedRun>> ReadRecordedRuns(const std::string& path) {
  absl::StatusOr<nlohmann::json> read = cli::ReadJsonFile(path, kResultsFile);
  if (!read.ok()) return read.status();
  const nlohmann::json& document = *read;
  const auto runs = document.is_object() ? document.find("runs") : document.end();
  if (runs == document.end() || !runs->is_array()) {
    return cli::FileError(
        path, kResultsFile,
        "expected an object with an array \"runs\", as bench_search --json prints");
  }
  std::vector<RecordedRun> recorded;
  for (size_t k = 0; k < runs->size(); ++k) {
    const std::string where = absl::StrCat("runs[", k, "]");
    if (!(*runs)[k].is_object()) {
      return cli::FileError(
          path, kResultsFile,
          absl::StrCat(where, ": expected an object, got ", (*runs)[k].type_name()));
    }
    absl::StatusOr<RecordedRun> r = RunFromJson((*runs)[k]);
    if (!r.ok()) {
      return cli::FileError(path, kResultsFile, absl::StrCat(where, ".", r.status().message()));
    }
    recorded.push_back(*std::move(r));
  }
  return recorded;
}

}  // namespace pumatune::bench

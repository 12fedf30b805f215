#include "tests/bench/scaling_results.h"

#include <map>
#include <tuple>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "client/files/text_file.h"

namespace pumatune::bench {
namespace {

// What the file errors call a results file.
constexpr absl::string_view kResultsFile = "results file";

nlohmann::ordered_json OrNull(const std::optional<double>& value) {
  return value.has_value() ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

// The field `name` of `row`, checked by `ok`, which `expected` describes.
absl::StatusOr<nlohmann::json> Field(const nlohmann::json& row, const char* name,
                                     bool (nlohmann::json::*ok)() const noexcept,
                                     absl::string_view expected) {
  const auto field = row.find(name);
  if (field == row.end()) return absl::InvalidArgumentError(absl::StrCat(name, ": missing"));
  if (!((*field).*ok)()) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": expected ", expected, ", got ", field->type_name()));
  }
  return *field;
}

// A time field: a number >= 0, or null for a target never reached.
absl::StatusOr<std::optional<double>> Time(const nlohmann::json& row, const char* name) {
  const auto field = row.find(name);
  if (field == row.end()) return absl::InvalidArgumentError(absl::StrCat(name, ": missing"));
  if (field->is_null()) return std::optional<double>();
  if (!field->is_number()) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": expected a number or null, got ", field->type_name()));
  }
  if (!(field->get<double>() >= 0)) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": below 0"));
  }
  return std::optional<double>(field->get<double>());
}

// A row from its object `j`; errors start with the field's name.
absl::StatusOr<ScalingRow> RowFromJson(const nlohmann::json& j) {
  ScalingRow r;
  absl::StatusOr<nlohmann::json> f = Field(j, "search", &nlohmann::json::is_string, "a string");
  if (!f.ok()) return f.status();
  r.search = f->get<std::string>();
  if (!IsDefaultSearch(r.search) && r.search != kPagmoSearch) {
    return absl::InvalidArgumentError(absl::StrCat("search: unknown, '", r.search, "'"));
  }
  struct Integer {
    const char* name;
    int64_t min, max;
    int64_t* out;
  };
  int64_t workers = 0, seed = 0;
  for (const Integer& i :
       {Integer{"workers", 1, 1 << 20, &workers}, Integer{"seed", 1, 1'000'000'000, &seed},
        Integer{"budget", 1, int64_t{1} << 40, &r.budget},
        Integer{"evaluations", 0, int64_t{1} << 40, &r.evaluations}}) {
    f = Field(j, i.name, &nlohmann::json::is_number_integer, "an integer");
    if (!f.ok()) return f.status();
    *i.out = f->get<int64_t>();
    if (*i.out < i.min || *i.out > i.max) {
      return absl::InvalidArgumentError(absl::StrCat(i.name, ": outside ", i.min, "..", i.max));
    }
  }
  r.workers = static_cast<int>(workers);
  r.seed = static_cast<int>(seed);
  if (r.evaluations > r.budget) {
    return absl::InvalidArgumentError("evaluations: outside 0..budget");
  }
  // A best of +inf or NaN would have been written as null; JSON has no other way to say it.
  for (const auto& [name, out] : {std::pair<const char*, double*>{"target", &r.target},
                                  std::pair<const char*, double*>{"best", &r.best},
                                  std::pair<const char*, double*>{"cpu_s", &r.cpu_s}}) {
    f = Field(j, name, &nlohmann::json::is_number, "a number");
    if (!f.ok()) return f.status();
    *out = f->get<double>();
  }
  if (!(r.cpu_s >= 0)) return absl::InvalidArgumentError("cpu_s: below 0");
  absl::StatusOr<std::optional<double>> t = Time(j, "time_to_target");
  if (!t.ok()) return t.status();
  r.time_to_target = *t;
  t = Time(j, "steps_to_target");
  if (!t.ok()) return t.status();
  r.steps_to_target = *t;
  return r;
}

}  // namespace

std::string DefaultSearchName(int islands, bool ga) {
  return absl::StrCat(kDefaultSearch, "-", islands, "x", ga ? "-ga" : "");
}

bool IsDefaultSearch(absl::string_view search) {
  if (search == kDefaultSearch) return true;
  if (!absl::ConsumePrefix(&search, "default-")) return false;
  absl::ConsumeSuffix(&search, "-ga");
  int islands = 0;  // written as StrCat writes it: no sign, no leading zeros
  return absl::ConsumeSuffix(&search, "x") && absl::SimpleAtoi(search, &islands) && islands >= 1 &&
         absl::StrCat(islands) == search;
}

std::vector<Speedup> Speedups(const std::vector<ScalingRow>& rows) {
  using Key = std::tuple<std::string, double, int, int64_t>;  // search, target, seed, budget
  std::map<Key, const ScalingRow*> one_worker;
  for (const ScalingRow& r : rows) {
    if (r.workers == 1) one_worker[{r.search, r.target, r.seed, r.budget}] = &r;
  }
  // t(1) / t(W), unset unless both are set and t(W) > 0.
  const auto ratio = [](const std::optional<double>& t1, const std::optional<double>& tw) {
    return t1.has_value() && tw.has_value() && *tw > 0 ? std::optional<double>(*t1 / *tw)
                                                       : std::optional<double>();
  };
  const auto per_worker = [](const std::optional<double>& speedup, int workers) {
    return speedup.has_value() ? std::optional<double>(*speedup / workers)
                               : std::optional<double>();
  };
  std::vector<Speedup> out;
  for (const ScalingRow& r : rows) {
    Speedup s;
    const auto base = one_worker.find({r.search, r.target, r.seed, r.budget});
    if (base != one_worker.end()) {
      s.speedup = ratio(base->second->time_to_target, r.time_to_target);
      s.speedup_steps = ratio(base->second->steps_to_target, r.steps_to_target);
      s.efficiency = per_worker(s.speedup, r.workers);
      s.efficiency_steps = per_worker(s.speedup_steps, r.workers);
    }
    out.push_back(s);
  }
  return out;
}

nlohmann::ordered_json RowsJson(const std::vector<ScalingRow>& rows) {
  const std::vector<Speedup> speedups = Speedups(rows);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (size_t k = 0; k < rows.size(); ++k) {
    const ScalingRow& r = rows[k];
    const Speedup& s = speedups[k];
    out.push_back({{"search", r.search},
                   {"workers", r.workers},
                   {"target", r.target},
                   {"time_to_target", OrNull(r.time_to_target)},
                   {"speedup", OrNull(s.speedup)},
                   {"efficiency", OrNull(s.efficiency)},
                   {"evaluations", r.evaluations},
                   {"best", r.best},
                   {"seed", r.seed},
                   {"budget", r.budget},
                   {"steps_to_target", OrNull(r.steps_to_target)},
                   {"speedup_steps", OrNull(s.speedup_steps)},
                   {"efficiency_steps", OrNull(s.efficiency_steps)},
                   {"cpu_s", r.cpu_s}});
  }
  return {{"rows", out}};
}

absl::StatusOr<std::vector<ScalingRow>> ReadRows(const std::string& path) {
  absl::StatusOr<nlohmann::json> read = cli::ReadJsonFile(path, kResultsFile);
  if (!read.ok()) return read.status();
  const nlohmann::json& document = *read;
  const auto rows = document.is_object() ? document.find("rows") : document.end();
  if (rows == document.end() || !rows->is_array()) {
    return cli::FileError(
        path, kResultsFile,
        "expected an object with an array \"rows\", as bench_scaling --json prints");
  }
  std::vector<ScalingRow> out;
  for (size_t k = 0; k < rows->size(); ++k) {
    const std::string where = absl::StrCat("rows[", k, "]");
    if (!(*rows)[k].is_object()) {
      return cli::FileError(
          path, kResultsFile,
          absl::StrCat(where, ": expected an object, got ", (*rows)[k].type_name()));
    }
    absl::StatusOr<ScalingRow> r = RowFromJson((*rows)[k]);
    if (!r.ok()) {
      return cli::FileError(path, kResultsFile, absl::StrCat(where, ".", r.status().message()));
    }
    out.push_back(*std::move(r));
  }
  return out;
}

}  // namespace pumatune::bench

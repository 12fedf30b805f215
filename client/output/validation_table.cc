#include "client/output/validation_table.h"

#include <algorithm>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "client/output/text_table.h"

namespace pumatune::cli {
namespace {

double Worst(const google::protobuf::RepeatedField<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

std::string Actuators(v1::ActuatorMode mode) {
  return absl::AsciiStrToLower(absl::StripPrefix(v1::ActuatorMode_Name(mode), "ACTUATOR_MODE_"));
}

}  // namespace

std::vector<std::string> ValidationHeader() {
  return {"scenario",         "actuators",         "plant",
          "J vs xm",          "RMS err (rad)",     "max err (rad)",
          "peak tau/tau_max", "saturated (%)",     "overshoot (%)",
          "settling (s)",     "growth / recovery", "status"};
}

std::vector<std::vector<std::string>> ValidationRows(const v1::Validation& validation) {
  std::vector<std::vector<std::string>> rows;
  for (const v1::ValidationRow& row : validation.rows()) {
    std::string extra = "-";
    if (row.growth() > 0) extra = absl::StrCat("growth x", FormatNumber(row.growth()));
    if (row.scenario() == "disturbance") extra = absl::StrCat(FormatNumber(row.recovery_s()), " s");
    rows.push_back({row.duration_s() == 5
                        ? row.scenario()
                        : absl::StrCat(row.scenario(), " ", FormatNumber(row.duration_s()), " s"),
                    Actuators(row.actuators()), row.variant_name(), FormatNumber(row.j()),
                    FormatNumber(Worst(row.rms_error())), FormatNumber(Worst(row.max_error())),
                    FormatNumber(Worst(row.peak_torque())),
                    FormatNumber(100 * Worst(row.saturation_fraction())),
                    FormatNumber(row.overshoot()), FormatNumber(row.settling_s()), extra,
                    row.diverged() ? "diverged"
                    : row.stiff()  ? "stiff"
                                   : "ok"});
  }
  return rows;
}

std::string ValidationSummary(const v1::Validation& validation) {
  int stopped = 0, over_limit = 0;
  for (const v1::ValidationRow& row : validation.rows()) {
    stopped += row.diverged() || row.stiff() ? 1 : 0;
    over_limit += Worst(row.peak_torque()) > 1 ? 1 : 0;
  }
  return absl::StrFormat("%d runs: %d diverged or stiff, %d asking more than tau_max",
                         validation.rows_size(), stopped, over_limit);
}

std::string ValidationTable(const v1::Validation& validation) {
  TextTable table(ValidationHeader());
  for (std::vector<std::string>& row : ValidationRows(validation)) table.AddRow(std::move(row));
  return absl::StrCat(table.Format(), ValidationSummary(validation), "\n");
}

}  // namespace pumatune::cli

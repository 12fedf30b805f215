#include "client/output/diagnostics_output.h"

#include "absl/strings/str_format.h"
#include "client/output/json_output.h"
#include "client/output/text_table.h"

namespace pumatune::cli {

nlohmann::ordered_json DiagnosticsToJson(const sim::Diagnostics& d) {
  return {{"rms_error", VectorToJson(d.rms_error)},
          {"max_error", VectorToJson(d.max_error)},
          {"settling_time", VectorToJson(d.settling_time)},
          {"overshoot", VectorToJson(d.overshoot)},
          {"max_tau", VectorToJson(d.max_tau)},
          {"saturation_fraction", VectorToJson(d.saturation_fraction)},
          {"diverged", d.diverged},
          {"t_stop", d.t_stop},
          {"wall_time", d.wall_time}};
}

std::string FormatSimResult(const sim::SimResult& result) {
  const sim::Diagnostics& d = result.diagnostics;
  TextTable joints({"joint", "rms error (rad)", "max error (rad)", "settling (s)", "overshoot (%)",
                    "max |tau| (N·m)", "saturated (%)"});
  for (int i = 0; i < robot::kDof; ++i) {
    joints.AddRow({std::to_string(i + 1), FormatNumber(d.rms_error[i]),
                   FormatNumber(d.max_error[i]), FormatNumber(d.settling_time[i]),
                   FormatNumber(d.overshoot[i]), FormatNumber(d.max_tau[i]),
                   FormatNumber(100 * d.saturation_fraction[i])});
  }
  return absl::StrFormat("J = %.10g\n", result.J) + joints.Format() +
         absl::StrFormat("diverged: %s\nstopped at: %g s\nwall time: %.3f ms\n",
                         d.diverged ? "yes" : "no", d.t_stop, 1e3 * d.wall_time);
}

}  // namespace pumatune::cli

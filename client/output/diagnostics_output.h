// A simulation's fitness J and diagnostics (SPEC 4) as JSON and as a text report.
#pragma once

#include <string>

#include "nlohmann/json.hpp"
#include "worker/sim/simulator.h"

namespace pumatune::cli {

// {"rms_error": [6], "max_error": [6], "settling_time": [6], "overshoot": [6], "max_tau": [6],
//  "saturation_fraction": [6], "diverged": bool, "t_stop": s, "wall_time": s}
nlohmann::ordered_json DiagnosticsToJson(const sim::Diagnostics& diagnostics);

// J, then one row per joint (rms and max error, settling time, overshoot, max |tau|, time
// saturated), then whether it diverged, where it stopped and the wall time.
std::string FormatSimResult(const sim::SimResult& result);

}  // namespace pumatune::cli

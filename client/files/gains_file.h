// The gains file: MRAC gains as JSON with named genes (SPEC 2),
//   {"parameterization": "diagonal" | "full", "genes": {"Kp1": 123.0, ..., "mu": 0}}
// with every gene of the parameterization, named as control::DefaultGenes names them, and
// optionally "adaptation": the adaptation law the gains were tuned with (job.proto Adaptation in
// its JSON mapping, e.g. {"sigma": 0.1, "project": true, "freeze_on_saturation": true}); absent,
// SPEC eq. 26. Other top-level keys ("fitness", "job", "model", "comment", ...) are annotations,
// ignored on reading.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "nlohmann/json.hpp"
#include "worker/control/adaptation.h"
#include "worker/control/gains.h"

namespace pumatune::cli {

// Gains from a parsed gains document. INVALID_ARGUMENT names the field: "parameterization",
// "genes", "genes.Kv3: missing", "genes.Kx1: unknown gene", a non-number or non-finite value.
absl::StatusOr<control::MracGains> GainsFromJson(const nlohmann::json& document);

// The document for `gains`: the annotations' keys first, then "parameterization" and "genes" in
// genome order.
nlohmann::ordered_json GainsToJson(const control::MracGains& gains,
                                   const nlohmann::ordered_json& annotations = {});

// Reads and checks the gains file at `path`. INVALID_ARGUMENT names the file and the problem:
// unreadable, malformed JSON (with the parser's position), or a field as in GainsFromJson.
absl::StatusOr<control::MracGains> ReadGainsFile(const std::string& path);

// The gains file's adaptation law (eq. 26 when it has none); INVALID_ARGUMENT names the file
// and "adaptation..." for one that does not parse or is out of range.
absl::StatusOr<control::AdaptationOptions> ReadGainsAdaptation(const std::string& path);

// Writes GainsToJson(gains, annotations) to `path`, indented, with a final newline.
absl::Status WriteGainsFile(const std::string& path, const control::MracGains& gains,
                            const nlohmann::ordered_json& annotations = {});

}  // namespace pumatune::cli

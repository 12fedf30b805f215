#include "client/files/gains_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "client/files/text_file.h"
#include "google/protobuf/util/json_util.h"
#include "worker/problems/tuning_mapping.h"

namespace pumatune::cli {
namespace {

// What the file errors call a gains file.
constexpr absl::string_view kGainsFile = "gains file";

}  // namespace

absl::StatusOr<control::MracGains> GainsFromJson(const nlohmann::json& document) {
  if (!document.is_object()) {
    return absl::InvalidArgumentError(
        absl::StrCat("expected a JSON object at the top level, got ", document.type_name()));
  }
  const auto p_field = document.find("parameterization");
  if (p_field == document.end()) {
    return absl::InvalidArgumentError("parameterization: missing; expected diagonal or full");
  }
  if (!p_field->is_string()) {
    return absl::InvalidArgumentError(
        absl::StrCat("parameterization: expected a string, got ", p_field->type_name()));
  }
  const absl::StatusOr<control::Parameterization> p =
      control::ParseParameterization(p_field->get<std::string>());
  if (!p.ok()) return p.status();

  const auto genes_field = document.find("genes");
  if (genes_field == document.end()) {
    return absl::InvalidArgumentError("genes: missing; expected an object of named genes");
  }
  if (!genes_field->is_object()) {
    return absl::InvalidArgumentError(
        absl::StrCat("genes: expected an object of named genes, got ", genes_field->type_name()));
  }
  const std::vector<control::Gene> genes = control::DefaultGenes(*p);
  for (const auto& item : genes_field->items()) {
    const std::string& name = item.key();
    const bool known = std::any_of(genes.begin(), genes.end(),
                                   [&name](const control::Gene& g) { return g.name == name; });
    if (!known) {
      return absl::InvalidArgumentError(absl::StrCat("genes.", name, ": unknown gene for the ",
                                                     control::ParameterizationName(*p),
                                                     " parameterization"));
    }
  }
  std::vector<double> genome;
  genome.reserve(genes.size());
  for (const control::Gene& gene : genes) {
    const auto value = genes_field->find(gene.name);
    if (value == genes_field->end()) {
      return absl::InvalidArgumentError(
          absl::StrFormat("genes.%s: missing; the %s parameterization needs all %d genes",
                          gene.name, control::ParameterizationName(*p), genes.size()));
    }
    if (!value->is_number()) {
      return absl::InvalidArgumentError(
          absl::StrCat("genes.", gene.name, ": expected a number, got ", value->type_name()));
    }
    const double x = value->get<double>();
    if (!std::isfinite(x)) {
      return absl::InvalidArgumentError(
          absl::StrCat("genes.", gene.name, ": not a finite number (", value->dump(), ")"));
    }
    genome.push_back(x);
  }
  return control::GainsFromGenome(*p, genome);
}

nlohmann::ordered_json GainsToJson(const control::MracGains& gains,
                                   const nlohmann::ordered_json& annotations) {
  nlohmann::ordered_json document = nlohmann::ordered_json::object();
  if (annotations.is_object()) document.update(annotations);
  document["parameterization"] = control::ParameterizationName(gains.parameterization);
  const std::vector<control::Gene> genes = control::DefaultGenes(gains.parameterization);
  const std::vector<double> genome = control::GenomeFromGains(gains);
  nlohmann::ordered_json named = nlohmann::ordered_json::object();
  for (size_t g = 0; g < genes.size(); ++g) named[genes[g].name] = genome[g];
  document["genes"] = named;
  return document;
}

absl::StatusOr<control::MracGains> ReadGainsFile(const std::string& path) {
  absl::StatusOr<nlohmann::json> document = ReadJsonFile(path, kGainsFile);
  if (!document.ok()) return document.status();
  absl::StatusOr<control::MracGains> gains = GainsFromJson(*document);
  if (!gains.ok()) return FileError(path, kGainsFile, gains.status().message());
  return gains;
}

absl::StatusOr<control::AdaptationOptions> ReadGainsAdaptation(const std::string& path) {
  absl::StatusOr<nlohmann::json> document = ReadJsonFile(path, kGainsFile);
  if (!document.ok()) return document.status();
  v1::Adaptation adaptation;
  if (document->is_object() && document->contains("adaptation")) {
    const auto parsed =
        google::protobuf::util::JsonStringToMessage((*document)["adaptation"].dump(), &adaptation);
    if (!parsed.ok()) {
      return FileError(path, kGainsFile,
                       absl::StrCat("adaptation: ", std::string(parsed.message())));
    }
  }
  absl::StatusOr<control::AdaptationOptions> options = problems::AdaptationFromProto(adaptation);
  absl::Status status =
      options.ok() ? control::ValidateAdaptationOptions(*options) : options.status();
  if (!status.ok()) {
    return FileError(path, kGainsFile, absl::StrCat("adaptation.", status.message()));
  }
  return options;
}

absl::Status WriteGainsFile(const std::string& path, const control::MracGains& gains,
                            const nlohmann::ordered_json& annotations) {
  std::ofstream out(path);
  if (!out) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot write '", path, "' (", std::strerror(errno), ")"));
  }
  out << GainsToJson(gains, annotations).dump(2) << "\n";
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("error writing '", path, "'"));
  return absl::OkStatus();
}

}  // namespace pumatune::cli

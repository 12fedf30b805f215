#include "tests/data/tuned_gains.h"

#include <fstream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "nlohmann/json.hpp"

namespace pumatune::testdata {
namespace {

absl::StatusOr<nlohmann::json> Load(const std::string& name) {
  const std::string path = absl::StrCat(PUMATUNE_TEST_DATA_DIR, "/", name, ".json");
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ", path));
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return absl::InvalidArgumentError(absl::StrCat(path, ": not JSON"));
  return j;
}

}  // namespace

absl::StatusOr<control::MracGains> TunedGains(const std::string& name) {
  absl::StatusOr<nlohmann::json> j = Load(name);
  if (!j.ok()) return j.status();
  const nlohmann::json& genome = (*j)["genome"];
  std::vector<double> genes;
  for (const control::Gene& gene : control::DefaultGenes(control::Parameterization::kDiagonal)) {
    if (!genome.contains(gene.name)) {
      return absl::InvalidArgumentError(absl::StrCat(name, ": no gene ", gene.name));
    }
    genes.push_back(genome[gene.name].get<double>());
  }
  return control::GainsFromGenome(control::Parameterization::kDiagonal, genes);
}

absl::StatusOr<double> TunedJRk4(const std::string& name) {
  absl::StatusOr<nlohmann::json> j = Load(name);
  if (!j.ok()) return j.status();
  return (*j)["J_rk4_1ms"].get<double>();
}

}  // namespace pumatune::testdata

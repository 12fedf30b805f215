#include "server/ga/problem.h"

#include <cassert>
#include <cmath>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_format.h"

namespace pumatune::ga {

absl::Status Problem::Validate(absl::Span<const Gene> genes) {
  if (genes.empty()) return absl::InvalidArgumentError("genes must not be empty, got 0 genes");
  absl::flat_hash_set<std::string> names;
  for (size_t j = 0; j < genes.size(); ++j) {
    const Gene& g = genes[j];
    if (g.name.empty()) {
      return absl::InvalidArgumentError(absl::StrFormat("genes[%d].name must not be empty", j));
    }
    if (!names.insert(g.name).second) {
      return absl::InvalidArgumentError(
          absl::StrFormat("genes[%d].name must be unique, got duplicate \"%s\"", j, g.name));
    }
    if (!std::isfinite(g.lo) || !std::isfinite(g.hi) || g.lo > g.hi) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "gene \"%s\" bounds must be finite with lo <= hi, got [%g, %g]", g.name, g.lo, g.hi));
    }
    if (g.log_scale && g.lo <= 0.0) {
      return absl::InvalidArgumentError(
          absl::StrFormat("gene \"%s\" is log-scale so lo must be > 0, got lo = %g", g.name, g.lo));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<Problem> Problem::Create(std::vector<Gene> genes) {
  if (absl::Status s = Validate(genes); !s.ok()) return s;
  return Problem(std::move(genes));
}

Problem::Problem(std::vector<Gene> genes) : genes_(std::move(genes)) {
  for (int j = 0; j < n_genes(); ++j) {
    lb_.push_back(Encode(j, genes_[j].lo));
    ub_.push_back(Encode(j, genes_[j].hi));
  }
}

double Problem::Decode(int gene, double x) const {
  return genes_[gene].log_scale ? std::pow(10.0, x) : x;
}

double Problem::Encode(int gene, double value) const {
  return genes_[gene].log_scale ? std::log10(value) : value;
}

void Problem::DecodeRows(absl::Span<const double> x, absl::Span<double> out) const {
  assert(x.size() == out.size() && x.size() % genes_.size() == 0);
  for (size_t i = 0; i < x.size(); ++i) out[i] = Decode(static_cast<int>(i % genes_.size()), x[i]);
}

}  // namespace pumatune::ga

#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace pumatune::ga {

// One tuned parameter, in problem units: lo <= value <= hi. A log-scale gene is searched in
// log10 space, so it needs lo > 0.
struct Gene {
  std::string name;
  double lo = 0.0;
  double hi = 1.0;
  bool log_scale = false;
};

// The genes of a minimisation problem. The GA works in the search space (x = value, or
// x = log10(value) for log-scale genes); the fitness sees problem units.
class Problem {
 public:
  // Names non-empty and distinct; lo, hi finite with lo <= hi; lo > 0 for log-scale genes.
  static absl::Status Validate(absl::Span<const Gene> genes);
  static absl::StatusOr<Problem> Create(std::vector<Gene> genes);

  int n_genes() const { return static_cast<int>(genes_.size()); }
  const std::vector<Gene>& genes() const { return genes_; }
  // Search-space bounds, n_genes each.
  const std::vector<double>& lb() const { return lb_; }
  const std::vector<double>& ub() const { return ub_; }

  // Search space -> problem units: value = x, or 10^x for log-scale genes.
  double Decode(int gene, double x) const;
  // Problem units -> search space: x = value, or log10(value).
  double Encode(int gene, double value) const;
  // Row-wise Decode of n rows of n_genes (x.size() == out.size()).
  void DecodeRows(absl::Span<const double> x, absl::Span<double> out) const;

 private:
  explicit Problem(std::vector<Gene> genes);

  std::vector<Gene> genes_;
  std::vector<double> lb_;
  std::vector<double> ub_;
};

}  // namespace pumatune::ga

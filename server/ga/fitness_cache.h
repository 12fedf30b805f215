#pragma once

#include <cstddef>
#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/types/span.h"
#include "server/ga/evaluator.h"

namespace pumatune::ga {

// Evaluations keyed by the exact bit pattern of a search-space genome (so 0.0 and -0.0 are
// different keys). The engine fills it with the previous generation's populations before each
// batch, so that elites, migrants and children identical to a living individual or to each other
// are not evaluated again (SPEC 5.6); what it holds is then a function of the stored state alone,
// which keeps evaluation counts identical after a resume and memory flat over a long run. Not
// thread-safe.
class FitnessCache {
 public:
  // nullptr if absent; valid until the next Insert.
  const Evaluation* Find(absl::Span<const double> genome) const;
  void Insert(absl::Span<const double> genome, Evaluation evaluation);
  void Clear() { map_.clear(); }
  size_t size() const { return map_.size(); }

  // The genome's bytes.
  static std::string Key(absl::Span<const double> genome);

 private:
  absl::flat_hash_map<std::string, Evaluation> map_;
};

}  // namespace pumatune::ga

#ifndef PUMATUNE_SERVER_GA_FITNESS_CACHE_H_
#define PUMATUNE_SERVER_GA_FITNESS_CACHE_H_

#include <cstddef>
#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/types/span.h"
#include "server/ga/evaluator.h"

namespace pumatune::ga {

// Evaluations keyed by the exact bit pattern of a search-space genome (so 0.0 and -0.0 are
// different keys), so that no genome is evaluated twice in a run (SPEC 5.6). Unbounded: it
// grows by at most K * (N - E) entries per generation. Not thread-safe.
class FitnessCache {
 public:
  // nullptr if absent; valid until the next Insert.
  const Evaluation* Find(absl::Span<const double> genome) const;
  void Insert(absl::Span<const double> genome, Evaluation evaluation);
  size_t size() const { return map_.size(); }

  // The genome's bytes.
  static std::string Key(absl::Span<const double> genome);

 private:
  absl::flat_hash_map<std::string, Evaluation> map_;
};

}  // namespace pumatune::ga

#endif  // PUMATUNE_SERVER_GA_FITNESS_CACHE_H_

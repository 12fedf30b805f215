#pragma once

#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"

namespace pumatune::ga {

// The outcome of one fitness evaluation: the fitness to minimise (finite, SPEC 4) and opaque
// diagnostics stored with the individual.
struct Evaluation {
  double fitness = 0.0;
  std::vector<double> diagnostics;
};

// Batch fitness evaluator (pagmo's bfe): where fitness is computed, separate from how the
// population evolves. Thread-compatible: the engine makes one call at a time, or one at a time
// per session (NewSession) when its units run on threads (unit_executor.h).
class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;

  // genomes: n_candidates x n_genes, row-major, in problem units; out.size() == n_candidates.
  // Writes out[i] for candidate i, whatever order the evaluations complete in. A non-OK
  // status fails the whole batch.
  virtual absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                                absl::Span<Evaluation> out) = 0;

  // Confirms results of the last Evaluate call (result verification, Options::verify): `which`
  // are indices into its batch and `out` holds that batch's results. An evaluator whose results
  // may be false (remote workers) has out[i], i in `which`, computed again elsewhere, and may
  // overwrite any entry of `out` it finds false. A non-OK status fails the whole batch. Local
  // evaluators are trusted: the default confirms everything as it is.
  virtual absl::Status Verify(absl::Span<const int> /*which*/, absl::Span<Evaluation> /*out*/) {
    return absl::OkStatus();
  }

  // An evaluator for one unit of the engine (an island's generation): its Evaluate and Verify
  // calls are that unit's batch, made from one thread, while other sessions' run beside them.
  // nullptr (the default): the units call this evaluator itself, which must then take calls from
  // several threads at once if they run on several (ThreadPoolEvaluator does: its batches share
  // nothing).
  virtual std::unique_ptr<BatchEvaluator> NewSession() { return nullptr; }
};

}  // namespace pumatune::ga

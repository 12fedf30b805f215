// The problems of one Connect stream (proto/pumatune/v1/worker.proto): each ProblemSpec is built
// once into an evaluable problem, keyed by problem_id, and tasks naming it are evaluated against
// it. An evaluation is a pure function of (problem, genome). No gRPC here.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"
#include "pumatune/v1/worker.pb.h"
#include "worker/problems/tuning_from_proto.h"

namespace pumatune::problems {

struct Evaluation {
  double fitness = 0;
  std::vector<double> diagnostics;  // for MRAC tuning, the layout of sim::DiagnosticNames
};

// Every problem's fitness is at least this (J, penalties, ZDT1, eq. 28 and the benchmarks are
// sums of non-negative terms): a result below it is a lie (server/pool/worker_pool.h).
inline constexpr double kLeastFitness = 0;

// A problem built from its spec: immutable, shared read-only by every evaluating thread.
class Problem {
 public:
  virtual ~Problem() = default;
  // INVALID_ARGUMENT for a genome of the wrong size or with a non-finite gene.
  virtual absl::StatusOr<Evaluation> Evaluate(absl::Span<const double> genome) const = 0;
  // How many diagnostics every evaluation returns.
  virtual int diagnostics_size() const = 0;
};

// The problem of `spec`. Defaults: benchmark function UNSPECIFIED is Rastrigin, dimension 0 is
// 10; for mrac see TuningFromProto, for path_point PathPointFromProto.
// INVALID_ARGUMENT names the field, e.g. "benchmark.function: unknown value 7" or
// "mrac.scenarios[0].weight: ...".
absl::StatusOr<std::shared_ptr<const Problem>> BuildProblem(const v1::ProblemSpec& spec);

// BuildProblem(spec)'s diagnostics_size(): what the coordinator checks each result against.
absl::StatusOr<int> DiagnosticsSize(const v1::ProblemSpec& spec);
// The diagnostics_size() of the MRAC problem built from `mrac` (sim::DiagnosticNames).
int DiagnosticsSize(const Tuning& mrac);

// Thread-safe: Add from the stream's reader, Evaluate from any number of threads.
class ProblemRegistry {
 public:
  // Builds and stores the problem of `spec`, replacing one of the same id. A spec that does not
  // build is stored as its error, so that every task naming it gets that error in its Result.
  absl::Status Add(const v1::ProblemSpec& spec);

  // Drops the problem of `problem_id` (CoordinatorMessage.forget_problem_id): tasks naming it
  // afterwards get the unknown-problem error. Evaluations already under way keep their problem.
  // An unknown id is ignored.
  void Forget(const std::string& problem_id);

  // The Result of `task` (task_id and attempt copied). `error` is set, and fitness left 0, for an
  // unknown problem_id, a problem whose spec was rejected, or a genome it cannot evaluate.
  v1::Result Evaluate(const v1::Task& task) const;

 private:
  mutable absl::Mutex mutex_;
  std::map<std::string, absl::StatusOr<std::shared_ptr<const Problem>>> problems_
      ABSL_GUARDED_BY(mutex_);
};

}  // namespace pumatune::problems

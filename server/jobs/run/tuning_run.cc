#include "server/jobs/run/tuning_run.h"

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "server/ga/engine.h"
#include "server/ga/stop_reason.h"
#include "server/ga/thread_unit_executor.h"
#include "server/jobs/queries/island_search.h"
#include "server/jobs/run/attempt_records.h"
#include "server/jobs/run/engine_state.h"
#include "server/jobs/run/verification.h"
#include "server/pool/remote_evaluator.h"
#include "worker/problems/validation_runs.h"

namespace pumatune::server {
namespace {

// The engine of a new job, or of one resumed from its last committed generation (SPEC 7
// Coordinator) with a "resumed from generation N" event put in `pending`.
absl::StatusOr<ga::Engine> StartEngine(int64_t job_id, const CompiledJob& compiled,
                                       const std::optional<int>& last, RemoteEvaluator* evaluator,
                                       std::vector<v1::JobEvent>& pending,
                                       const RunContext& context) {
  if (!last.has_value()) return ga::Engine::Create(compiled.problem, compiled.options, evaluator);
  absl::StatusOr<std::vector<v1::GenerationRecord>> records =
      context.store->generations().GetGenerations(job_id);
  if (!records.ok()) return records.status();
  absl::StatusOr<store::StoredGeneration> stored =
      context.store->generations().LoadGeneration(job_id, *last);
  if (!stored.ok()) return stored.status();
  absl::StatusOr<ga::State> state =
      FromRows(compiled.options, compiled.problem.n_genes(), *records, stored->individuals);
  if (!state.ok()) return state.status();
  v1::JobEvent& resumed = pending.emplace_back();
  resumed.set_kind(v1::JOB_EVENT_KIND_MESSAGE);
  resumed.set_message(absl::StrCat("resumed from generation ", *last));
  return ga::Engine::Resume(compiled.problem, compiled.options, evaluator, *std::move(state));
}

// Re-simulates an MRAC job's best at tolerances 100 times tighter, stores the verification and
// returns the part of the job's reason that tells it.
absl::StatusOr<std::string> VerifyBest(int64_t job_id, const CompiledJob& compiled,
                                       const ga::Outcome& outcome, const RunContext& context) {
  absl::StatusOr<double> J_verify = VerifyFitness(compiled.worker_problem.mrac(), outcome.genome);
  if (!J_verify.ok()) return J_verify.status();
  if (absl::Status s =
          context.store->results().RecordVerification(job_id, outcome.fitness, *J_verify);
      !s.ok()) {
    return s;
  }
  const v1::Verification v = store::MakeVerification(outcome.fitness, *J_verify);
  return absl::StrFormat("%s: J = %.6g at tolerances %g times tighter, %.3g %% from %.6g",
                         v.verified() ? "verified" : "unverified", *J_verify,
                         kVerifyToleranceFactor, 100 * v.rel_diff(), outcome.fitness);
}

// The best on the validation set (problems::ValidateGenome), stored; a one-line summary.
absl::StatusOr<std::string> ValidateBest(int64_t job_id, const CompiledJob& compiled,
                                         const ga::Outcome& outcome, const RunContext& context) {
  absl::StatusOr<v1::Validation> validation =
      problems::ValidateGenome(compiled.worker_problem.mrac(), outcome.genome);
  if (!validation.ok()) return validation.status();
  if (absl::Status s = context.store->results().RecordValidation(job_id, *validation); !s.ok()) {
    return s;
  }
  int stopped = 0, over_limit = 0;
  for (const v1::ValidationRow& row : validation->rows()) {
    if (row.diverged() || row.stiff()) ++stopped;
    if (*std::max_element(row.peak_torque().begin(), row.peak_torque().end()) > 1) ++over_limit;
  }
  return absl::StrFormat("validated on %d runs: %d diverged or stiff, %d asking more than tau_max",
                         validation->rows_size(), stopped, over_limit);
}

// The success reason: the stop, the polish, the cost of verification, and for MRAC the
// verification and validation of the best.
absl::StatusOr<std::string> Conclude(int64_t job_id, const CompiledJob& compiled,
                                     const ga::Engine& engine, const ga::Outcome& outcome,
                                     const RemoteEvaluator& evaluator,
                                     const std::optional<int>& last, const RunContext& context) {
  std::string reason = absl::StrCat("stopped by ", std::string(ga::StopReasonName(outcome.reason)));
  if (const std::optional<ga::PolishState>& polish = engine.state().polish) {
    const ga::State& state = engine.state();
    absl::StrAppend(
        &reason, absl::StrFormat("; polished in %d iterations of %d evaluations from %.6g",
                                 polish->search.iteration, polish->search.evaluations,
                                 state.best_history[state.generation - polish->search.iteration]));
  }
  if (compiled.options.verify != ga::VerifyPolicy::kNone) {
    // Counted since this run began: a resumed job's earlier runs are not in it.
    absl::StrAppend(&reason, "; ", DescribeTally(evaluator.tally()),
                    last.has_value() ? absl::StrCat(" since resuming at generation ", *last) : "");
  }
  if (!compiled.worker_problem.has_mrac()) return reason;
  absl::StatusOr<std::string> verified = VerifyBest(job_id, compiled, outcome, context);
  if (!verified.ok()) return WithContext("verifying the best failed: ", verified.status());
  absl::StrAppend(&reason, "; ", *verified);
  absl::StatusOr<std::string> validated = ValidateBest(job_id, compiled, outcome, context);
  if (!validated.ok()) return WithContext("validating the best failed: ", validated.status());
  absl::StrAppend(&reason, "; ", *validated);
  return reason;
}

}  // namespace

absl::StatusOr<std::string> RunTuningJob(int64_t job_id, const CompiledJob& compiled,
                                         const RunContext& context) {
  v1::ProblemSpec problem = compiled.worker_problem;
  problem.set_problem_id(absl::StrCat("job-", job_id));
  RemoteEvaluator evaluator(context.pool, job_id, problem, compiled.check, context.stop);
  const int n_genes = compiled.problem.n_genes();
  // Every island's batch out at once, each on its own session of the evaluator: no worker waits
  // while an island has work (engine.h). It outlives the engine, which drains it.
  ga::ThreadUnitExecutor units;

  absl::StatusOr<std::optional<int>> last =
      context.store->generations().LastCommittedGeneration(job_id);
  if (!last.ok()) return last.status();
  // Events that go into the next generation's transaction, ahead of its GENERATION event.
  std::vector<v1::JobEvent> pending;
  absl::StatusOr<ga::Engine> engine =
      StartEngine(job_id, compiled, *last, &evaluator, pending, context);
  if (!engine.ok()) return engine.status();
  engine->set_executor(&units);

  absl::Status commit_error = absl::OkStatus();
  engine->set_cancel([&] { return context.stop() || !commit_error.ok(); });
  engine->set_observer([&](const ga::GenerationEvent& event, const ga::State& state) {
    GenerationRows rows = ToRows(job_id, event, state, n_genes);
    const std::vector<Attempt> taken = context.pool->TakeAttempts(job_id);
    const std::vector<store::AttemptRow> attempts = AttemptRows(taken);
    for (v1::JobEvent& e : AttemptEvents(taken)) pending.push_back(std::move(e));
    for (v1::JobEvent& e : MessageEvents(evaluator.TakeNotes())) pending.push_back(std::move(e));
    v1::JobEvent& generation_event = pending.emplace_back();
    generation_event.set_kind(v1::JOB_EVENT_KIND_GENERATION);
    generation_event.set_message(absl::StrCat("generation ", event.generation, " committed"));
    *generation_event.mutable_generation() = rows.record;
    const absl::Time commit_start = absl::Now();
    absl::Status s = context.store->generations().CommitGeneration(
        rows.record, rows.individuals, absl::MakeSpan(pending), attempts);
    if (!s.ok()) {
      commit_error = s;
      return;
    }
    if (context.metrics != nullptr)
      context.metrics->GenerationCommitted(absl::Now() - commit_start);
    for (v1::JobEvent& e : pending) {
      if (e.has_generation()) FillIslandSearch(compiled.options, n_genes, *e.mutable_generation());
      context.hub->Publish(e);
    }
    pending.clear();
  });

  absl::StatusOr<ga::Outcome> outcome = engine->Run();
  if (!commit_error.ok()) return WithContext("recording failed: ", commit_error);
  if (context.stop()) return absl::CancelledError("stopped");
  if (!outcome.ok()) return outcome.status();
  return Conclude(job_id, compiled, *engine, *outcome, evaluator, *last, context);
}

}  // namespace pumatune::server

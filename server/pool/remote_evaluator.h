// ga::BatchEvaluator over the coordinator's worker pool: one job's batches go to whichever
// workers are connected, and come back by index.
//
// Workers are not trusted (issue 15). Besides the pool's checks on arrival (worker_pool.h),
// Verify confirms results by replication, as BOINC does but exactly: an evaluation is a pure
// function of the genome and the problem, bit-identical on every worker of one build (SPEC 7),
// so two honest workers agree bit for bit, fitness and diagnostics. Each result to confirm is
// evaluated again by a worker other than the one that produced it; if the two differ, by further
// distinct workers until two agree (at most kMaxVoters in all, else the batch fails). Workers are
// told apart by name (one stream per name; with --worker-tokens a name is bound to its token), so
// a worker that reconnects never votes on its own result. The agreed
// result is kept and every worker that gave another is quarantined; every other result of the
// batch that a quarantined worker produced, and no vote confirmed, is evaluated again by the
// others. With only the producer connected there is no one to ask: the result stays as it is,
// unconfirmed, and a note says so once per job.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "pumatune/v1/worker.pb.h"
#include "server/ga/evaluator.h"
#include "server/pool/worker_pool.h"

namespace pumatune::server {

// Workers asked about one result, the producer included, before the batch fails.
inline constexpr int kMaxVoters = 5;

// What verification did over one run of a job (for its final reason: the cost of verification).
struct VerifyTally {
  int64_t evaluations = 0;  // results of Evaluate batches
  int64_t replicas = 0;     // results asked again of a second or later worker
  int64_t unconfirmed = 0;  // results no other worker could be asked about
  int64_t mismatches = 0;   // results on which workers disagreed
};

// "replication: 129 replicas for 1245 evaluations (10.4 %), 0 disagreements, 0 unconfirmed".
std::string DescribeTally(const VerifyTally& tally);

class RemoteEvaluator final : public ga::BatchEvaluator {
 public:
  // `pool` must outlive the evaluator; `cancelled` is polled while a batch waits. Every result
  // must pass `check` (the job's, CompiledJob::check).
  RemoteEvaluator(WorkerPool* pool, int64_t job_id, v1::ProblemSpec problem, ResultCheck check,
                  std::function<bool()> cancelled);

  absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                        absl::Span<ga::Evaluation> out) override;
  absl::Status Verify(absl::Span<const int> which, absl::Span<ga::Evaluation> out) override;
  // One unit's batch and its verification, beside other sessions' on other threads; the tally
  // and the notes are the evaluator's.
  std::unique_ptr<ga::BatchEvaluator> NewSession() override;

  // What happened since the last call that the job's events should say (mismatches,
  // quarantines, the first unconfirmed result).
  std::vector<std::string> TakeNotes();
  VerifyTally tally() const;

 private:
  class Session;
  struct Ballot;
  // A batch: its genomes (row-major), who produced each result, which a vote confirmed.
  struct Batch {
    std::vector<double> genomes;
    int n_genes = 0;
    std::vector<std::string> producers;
    std::vector<bool> confirmed;

    absl::Span<const double> Genome(int i) const;
  };

  absl::Status EvaluateBatch(Batch& batch, absl::Span<const double> genomes, int n_genes,
                             absl::Span<ga::Evaluation> out);
  absl::Status VerifyBatch(Batch& batch, absl::Span<const int> which,
                           absl::Span<ga::Evaluation> out);
  // Verify's three steps. Vote: rounds of replicas, each open ballot asking one more worker that
  // has not voted on it, until two agree, none is left (the worse of two disagreeing results
  // stands), or kMaxVoters disagree (DATA_LOSS). Count: the agreed results stand, and whoever
  // answered otherwise is convicted (worker → why). Redo: the convicted are quarantined and the
  // unconfirmed results they produced are evaluated again by others.
  absl::Status Vote(Batch& batch, std::vector<Ballot>& ballots, absl::Span<ga::Evaluation> out);
  std::map<std::string, std::string> Count(Batch& batch, std::vector<Ballot>& ballots,
                                           absl::Span<ga::Evaluation> out);
  absl::Status Redo(Batch& batch, const std::map<std::string, std::string>& convicted,
                    absl::Span<ga::Evaluation> out);
  // Evaluates the batch's genomes `which` again, each barred from `barred[j]`; out[j] and
  // producers[j] for which[j].
  absl::Status Replicate(const Batch& batch, absl::Span<const int> which,
                         const std::vector<std::set<std::string>>& barred,
                         std::vector<ga::Evaluation>& out, std::vector<std::string>& producers);
  void Note(std::string note);

  WorkerPool* pool_;
  int64_t job_id_;
  v1::ProblemSpec problem_;
  ResultCheck check_;
  std::function<bool()> cancelled_;
  Batch batch_;  // Evaluate's and Verify's own
  mutable absl::Mutex mu_;
  VerifyTally tally_ ABSL_GUARDED_BY(mu_);
  std::vector<std::string> notes_ ABSL_GUARDED_BY(mu_);
};

}  // namespace pumatune::server

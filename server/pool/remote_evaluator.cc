#include "server/pool/remote_evaluator.h"

#include <bit>
#include <map>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace pumatune::server {
namespace {

bool SameBits(double a, double b) {
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

// Equal bit for bit: fitness and every diagnostic.
bool SameResult(const ga::Evaluation& a, const ga::Evaluation& b) {
  if (!SameBits(a.fitness, b.fitness) || a.diagnostics.size() != b.diagnostics.size()) {
    return false;
  }
  for (size_t i = 0; i < a.diagnostics.size(); ++i) {
    if (!SameBits(a.diagnostics[i], b.diagnostics[i])) return false;
  }
  return true;
}

}  // namespace

// One result's votes: who answered what, the producer first.
struct RemoteEvaluator::Ballot {
  using Vote = std::pair<std::string, ga::Evaluation>;
  int index = 0;
  std::vector<Vote> votes;
  int agreed = -1;  // the vote that a later one repeated, or -1
};

std::string DescribeTally(const VerifyTally& t) {
  return absl::StrFormat(
      "replication: %d replicas for %d evaluations (%.1f %%), %d disagreements, %d unconfirmed",
      t.replicas, t.evaluations, t.evaluations > 0 ? 100.0 * t.replicas / t.evaluations : 0.0,
      t.mismatches, t.unconfirmed);
}

RemoteEvaluator::RemoteEvaluator(WorkerPool* pool, int64_t job_id, v1::ProblemSpec problem,
                                 ResultCheck check, std::function<bool()> cancelled)
    : pool_(pool),
      job_id_(job_id),
      problem_(std::move(problem)),
      check_(check),
      cancelled_(std::move(cancelled)) {}

class RemoteEvaluator::Session final : public ga::BatchEvaluator {
 public:
  explicit Session(RemoteEvaluator& parent) : parent_(parent) {}
  absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                        absl::Span<ga::Evaluation> out) override {
    return parent_.EvaluateBatch(batch_, genomes, n_genes, out);
  }
  absl::Status Verify(absl::Span<const int> which, absl::Span<ga::Evaluation> out) override {
    return parent_.VerifyBatch(batch_, which, out);
  }

 private:
  RemoteEvaluator& parent_;
  Batch batch_;
};

absl::Status RemoteEvaluator::Evaluate(absl::Span<const double> genomes, int n_genes,
                                       absl::Span<ga::Evaluation> out) {
  return EvaluateBatch(batch_, genomes, n_genes, out);
}

absl::Status RemoteEvaluator::Verify(absl::Span<const int> which, absl::Span<ga::Evaluation> out) {
  return VerifyBatch(batch_, which, out);
}

std::unique_ptr<ga::BatchEvaluator> RemoteEvaluator::NewSession() {
  return std::make_unique<Session>(*this);
}

VerifyTally RemoteEvaluator::tally() const {
  absl::MutexLock lock(&mu_);
  return tally_;
}

void RemoteEvaluator::Note(std::string note) {
  absl::MutexLock lock(&mu_);
  notes_.push_back(std::move(note));
}

absl::Status RemoteEvaluator::EvaluateBatch(Batch& batch, absl::Span<const double> genomes,
                                            int n_genes, absl::Span<ga::Evaluation> out) {
  batch.genomes.assign(genomes.begin(), genomes.end());
  batch.n_genes = n_genes;
  batch.confirmed.assign(out.size(), false);
  {
    absl::MutexLock lock(&mu_);
    tally_.evaluations += static_cast<int64_t>(out.size());
  }
  return pool_->Evaluate(job_id_, problem_, genomes, n_genes, out, cancelled_, check_,
                         {{}, &batch.producers});
}

absl::Span<const double> RemoteEvaluator::Batch::Genome(int i) const {
  return absl::MakeConstSpan(genomes).subspan(static_cast<size_t>(i) * n_genes, n_genes);
}

absl::Status RemoteEvaluator::Replicate(const Batch& batch, absl::Span<const int> which,
                                        const std::vector<std::set<std::string>>& barred,
                                        std::vector<ga::Evaluation>& out,
                                        std::vector<std::string>& producers) {
  std::vector<double> genomes;
  for (int i : which) {
    const absl::Span<const double> g = batch.Genome(i);
    genomes.insert(genomes.end(), g.begin(), g.end());
  }
  out.assign(which.size(), {});
  return pool_->Evaluate(job_id_, problem_, genomes, batch.n_genes, absl::MakeSpan(out), cancelled_,
                         check_, {barred, &producers});
}

absl::Status RemoteEvaluator::VerifyBatch(Batch& batch, absl::Span<const int> which,
                                          absl::Span<ga::Evaluation> out) {
  std::vector<Ballot> ballots;
  for (int i : which) {
    if (batch.confirmed[i]) continue;
    ballots.push_back({i, {{batch.producers[i], out[i]}}});
  }
  if (absl::Status s = Vote(batch, ballots, out); !s.ok()) return s;
  return Redo(batch, Count(batch, ballots, out), out);
}

absl::Status RemoteEvaluator::Vote(Batch& batch, std::vector<Ballot>& ballots,
                                   absl::Span<ga::Evaluation> out) {
  std::vector<Ballot*> open;
  for (Ballot& b : ballots) open.push_back(&b);
  while (!open.empty()) {
    std::vector<int> indices;
    std::vector<std::set<std::string>> barred;
    for (Ballot* b : open) {
      indices.push_back(b->index);
      std::set<std::string>& voters = barred.emplace_back();
      for (const auto& [worker, result] : b->votes) voters.insert(worker);
    }
    std::vector<ga::Evaluation> replicas;
    std::vector<std::string> who;
    if (absl::Status s = Replicate(batch, indices, barred, replicas, who); !s.ok()) return s;
    std::vector<Ballot*> still_open;
    for (size_t j = 0; j < open.size(); ++j) {
      Ballot& b = *open[j];
      if (who[j].empty() && b.votes.size() >= 2) {
        // Two workers disagree and no third is connected to decide: the worse result is used,
        // since a liar gains by claiming better.
        Ballot::Vote* worse = &b.votes[0];
        for (Ballot::Vote& v : b.votes) {
          if (v.second.fitness > worse->second.fitness) worse = &v;
        }
        out[b.index] = worse->second;
        batch.producers[b.index] = worse->first;
        Note(absl::StrFormat(
            "verification: workers disagree on batch candidate %d and no other worker is "
            "connected to decide; the worse result, fitness %.17g of worker %s, is used",
            b.index, worse->second.fitness, worse->first));
        continue;
      }
      if (who[j].empty()) {
        // No connected worker is left to ask.
        bool first = false;
        {
          absl::MutexLock lock(&mu_);
          first = ++tally_.unconfirmed == 1;
        }
        if (first) {
          Note(absl::StrFormat(
              "verification: a result of worker %s could not be confirmed, no other worker is "
              "connected; such results are used unconfirmed",
              b.votes[0].first));
        }
        continue;
      }
      {
        absl::MutexLock lock(&mu_);
        ++tally_.replicas;
      }
      for (size_t v = 0; v < b.votes.size() && b.agreed < 0; ++v) {
        if (SameResult(b.votes[v].second, replicas[j])) b.agreed = static_cast<int>(v);
      }
      b.votes.emplace_back(who[j], std::move(replicas[j]));
      if (b.agreed >= 0) continue;
      if (b.votes.size() == 2) {
        absl::MutexLock lock(&mu_);
        ++tally_.mismatches;
      }
      if (static_cast<int>(b.votes.size()) >= kMaxVoters) {
        std::vector<std::string> voters;
        for (const auto& [worker, result] : b.votes) voters.push_back(worker);
        return absl::DataLossError(
            absl::StrFormat("no two of the workers %s agree on the result of batch candidate %d",
                            absl::StrJoin(voters, ", "), b.index));
      }
      still_open.push_back(&b);
    }
    open = std::move(still_open);
  }

  return absl::OkStatus();
}

std::map<std::string, std::string> RemoteEvaluator::Count(Batch& batch,
                                                          std::vector<Ballot>& ballots,
                                                          absl::Span<ga::Evaluation> out) {
  std::map<std::string, std::string> convicted;  // worker id → why
  for (Ballot& b : ballots) {
    if (b.agreed < 0) continue;
    const ga::Evaluation& agreed = b.votes[b.agreed].second;
    std::vector<std::string> agreeing;
    for (const auto& [worker, result] : b.votes) {
      if (SameResult(result, agreed)) agreeing.push_back(worker);
    }
    for (const auto& [worker, result] : b.votes) {
      if (SameResult(result, agreed) || convicted.contains(worker)) continue;
      convicted[worker] = absl::StrFormat(
          "its result for batch candidate %d, fitness %.17g, differs from fitness %.17g of "
          "workers %s",
          b.index, result.fitness, agreed.fitness, absl::StrJoin(agreeing, " and "));
    }
    out[b.index] = agreed;
    batch.producers[b.index] = agreeing[0];
    batch.confirmed[b.index] = true;
  }
  return convicted;
}

absl::Status RemoteEvaluator::Redo(Batch& batch,
                                   const std::map<std::string, std::string>& convicted,
                                   absl::Span<ga::Evaluation> out) {
  if (convicted.empty()) return absl::OkStatus();
  for (const auto& [worker, why] : convicted) {
    pool_->Quarantine(worker, why);
    Note(absl::StrCat("worker ", worker, " quarantined by verification: ", why));
  }
  // Nothing a liar produced is kept unless a vote confirmed it.
  std::vector<int> redo;
  for (size_t i = 0; i < batch.producers.size(); ++i) {
    if (!batch.confirmed[i] && convicted.contains(batch.producers[i])) {
      redo.push_back(static_cast<int>(i));
    }
  }
  if (redo.empty()) return absl::OkStatus();
  std::vector<std::set<std::string>> barred(redo.size());
  for (size_t j = 0; j < redo.size(); ++j) barred[j] = {batch.producers[redo[j]]};
  std::vector<ga::Evaluation> again;
  std::vector<std::string> who;
  if (absl::Status s = Replicate(batch, redo, barred, again, who); !s.ok()) return s;
  for (size_t j = 0; j < redo.size(); ++j) {
    if (who[j].empty()) {
      return absl::UnavailableError(absl::StrFormat(
          "batch candidate %d was evaluated by quarantined worker %s and no other worker is "
          "connected",
          redo[j], batch.producers[redo[j]]));
    }
    out[redo[j]] = std::move(again[j]);
    batch.producers[redo[j]] = who[j];
  }
  Note(absl::StrFormat("verification: %d results of quarantined workers evaluated again",
                       redo.size()));
  return absl::OkStatus();
}

std::vector<std::string> RemoteEvaluator::TakeNotes() {
  absl::MutexLock lock(&mu_);
  return std::exchange(notes_, {});
}

}  // namespace pumatune::server

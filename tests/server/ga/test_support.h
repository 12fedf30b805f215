#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"
#include "server/ga/evaluator.h"
#include "server/ga/hybrid_polish.h"
#include "server/ga/population/state.h"
#include "server/ga/problem.h"

namespace pumatune::ga::testing {

// f(x) = sum x_i^2, minimum 0 at x = 0.
inline double Sphere(absl::Span<const double> x) {
  double f = 0.0;
  for (double v : x) f += v * v;
  return f;
}

// f(x) = 10 n + sum (x_i^2 - 10 cos(2 pi x_i)), minimum 0 at x = 0.
inline double Rastrigin(absl::Span<const double> x) {
  double f = 10.0 * x.size();
  for (double v : x) f += v * v - 10.0 * std::cos(2.0 * std::numbers::pi * v);
  return f;
}

inline Problem BoxProblem(int n_genes, double lo, double hi) {
  std::vector<Gene> genes;
  for (int j = 0; j < n_genes; ++j) genes.push_back({absl::StrFormat("x%d", j), lo, hi, false});
  return *Problem::Create(std::move(genes));
}

inline Evaluation WithDiagnostics(double f) { return {f, {f, -f}}; }

// Evaluates a batch in reverse order on 3 threads with pseudo-random sleeps, writing by index,
// and records every genome it was given and the batch sizes.
class ScrambledEvaluator : public BatchEvaluator {
 public:
  explicit ScrambledEvaluator(std::function<double(absl::Span<const double>)> f)
      : f_(std::move(f)) {}

  absl::Status Evaluate(absl::Span<const double> genomes, int n_genes,
                        absl::Span<Evaluation> out) override {
    const size_t n = out.size();
    batch_sizes.push_back(static_cast<int>(n));
    seen.insert(seen.end(), genomes.begin(), genomes.end());
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t k = next++; k < n; k = next++) {
        const size_t i = n - 1 - k;
        std::this_thread::sleep_for(std::chrono::microseconds((i * 7919) % 50));
        out[i] = WithDiagnostics(f_(genomes.subspan(i * n_genes, n_genes)));
      }
    };
    std::thread a(work), b(work);
    work();
    a.join();
    b.join();
    return absl::OkStatus();
  }

  std::vector<int> batch_sizes;
  std::vector<double> seen;  // Every genome received, row after row.

 private:
  std::function<double(absl::Span<const double>)> f_;
};

inline bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Bit-exact comparison of a State but the wall time and the evaluation count.
inline bool SameState(const State& a, const State& b) {
  if (a.seed != b.seed || a.generation != b.generation || a.islands.size() != b.islands.size() ||
      !SameBits(a.best_history, b.best_history) || a.migrations != b.migrations ||
      a.polish.has_value() != b.polish.has_value()) {
    return false;
  }
  if (a.polish && !SameBits(PackPolish(*a.polish), PackPolish(*b.polish))) return false;
  for (size_t k = 0; k < a.islands.size(); ++k) {
    const IslandState& x = a.islands[k];
    const IslandState& y = b.islands[k];
    if (!SameBits(x.genomes, y.genomes) || !SameBits(x.scores, y.scores) || x.ids != y.ids ||
        x.diagnostics.size() != y.diagnostics.size() || !SameBits(x.best_history, y.best_history) ||
        x.step_size != y.step_size || (x.algorithm == nullptr) != (y.algorithm == nullptr)) {
      return false;
    }
    if (x.algorithm && !SameBits(x.algorithm->Pack(), y.algorithm->Pack())) return false;
    for (size_t i = 0; i < x.diagnostics.size(); ++i) {
      if (!SameBits(x.diagnostics[i], y.diagnostics[i])) return false;
    }
  }
  return true;
}

}  // namespace pumatune::ga::testing

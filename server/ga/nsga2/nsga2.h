#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "server/ga/nsga2/sorting.h"

namespace pumatune::ga {

// NSGA-II variation parameters (Deb, Pratap, Agarwal, Meyarivan 2002, simulation settings:
// crossover probability 0.9, mutation probability 1/n, eta_m = 20; the paper's eta_c = 20, ours is
// 15, the default of pymoo's NSGA2).
struct Nsga2Options {
  double eta_c = 15.0;                 // SBX distribution index.
  double eta_m = 20.0;                 // Polynomial mutation distribution index.
  double crossover_probability = 0.9;  // Per pair of parents.
  double mutation_probability = 0.0;   // Per gene; 0 means 1 / n_genes.
};

// eta_c, eta_m finite and > 0; both probabilities in [0, 1]. Errors name the field,
// e.g. "nsga2.eta_c must be finite and > 0, got -1".
absl::Status Validate(const Nsga2Options& options);

// One NSGA-II generation's children (sec. III-C): N = ranking.rank.size() parents, N x n
// row-major in `parents` with n = lb.size(), ranked by RankAndCrowd of their objectives. For
// each pair of children: two CrowdedTournament winners; with probability
// crossover_probability SbxCrossover(eta_c), else copies; then PolynomialMutation of each
// child. An odd N drops the last pair's second child. Draws come from the Streams
// (seed, island, generation, kNsgaSelection / kNsgaCrossover / kNsgaMutation), so the same
// inputs give the same children bit for bit. Returns N x n children inside [lb, ub].
std::vector<double> Offspring(absl::Span<const double> parents, const Ranking& ranking,
                              absl::Span<const double> lb, absl::Span<const double> ub,
                              const Nsga2Options& options, uint64_t seed, int island,
                              int generation);

// Elitist replacement (sec. III-C): of the k points of the k x m `objectives` (parents and
// children together, k = 2N in NSGA-II), keep `n` <= k: whole fronts in rank order, then from
// the first front that does not fit, the point of least CrowdingDistance within what is left of
// that front is dropped (ties: the higher index) and the distances recomputed, until it fits
// (Kukkonen, Deb 2006, "Improved pruning of non-dominated solutions based on crowding distance
// for bi-objective optimization problems", CEC: a one-shot cut leaves gaps where neighbours go
// together). Fronts by constrained domination when `violations` are given (sorting.h). Returns
// the survivors' indices, front by front, each front in increasing index. O((l - room) m l log l)
// for a cut front of l points.
std::vector<int> Survivors(absl::Span<const double> objectives, int n_objectives, int n,
                           absl::Span<const double> violations = {});

}  // namespace pumatune::ga

#pragma once

#include <vector>

#include "absl/types/span.h"

namespace pumatune::ga {

// Non-dominated fronts of k points (Deb, Pratap, Agarwal, Meyarivan 2002, NSGA-II, sec. III-A),
// for minimisation: p dominates q iff f_j(p) <= f_j(q) for every objective j and
// f_j(p) < f_j(q) for at least one. Equal points dominate neither, so they share a front.
struct Fronts {
  // fronts[0] is the non-dominated set, fronts[r] is non-dominated once fronts[0..r-1] are
  // removed; each front lists point indices in increasing order.
  std::vector<std::vector<int>> fronts;
  // rank[i] = r for point i in fronts[r] (0 = best).
  std::vector<int> rank;
};

// The rank and crowding distance of every point: what the crowded-comparison operator needs.
struct Ranking {
  std::vector<int> rank;
  std::vector<double> crowding;
};

// Fast non-dominated sort (NSGA-II sec. III-A, O(m k^2)). `objectives` is k x m row-major,
// finite, m = n_objectives >= 1. With `violations` (k values >= 0; empty: all 0), domination is
// constrained (NSGA-II sec. V): p dominates q iff p is feasible (violation 0) and q is not, or
// both are infeasible and p violates less, or both are feasible and p dominates q as above.
Fronts NonDominatedSort(absl::Span<const double> objectives, int n_objectives,
                        absl::Span<const double> violations = {});

// Crowding distance (NSGA-II sec. III-B) of the points `front` (indices into the k x m
// `objectives`), returned in the order of `front`. For each objective j the front is sorted by
// f_j, ties by position in `front`; the first and last points get infinity and each interior
// point i adds (f_j(next) - f_j(previous)) / (f_j^max - f_j^min), nothing when f_j^max = f_j^min.
// A front of one or two points is all infinity.
std::vector<double> CrowdingDistance(absl::Span<const double> objectives, int n_objectives,
                                     absl::Span<const int> front);

// NonDominatedSort, then CrowdingDistance within each front, per point.
Ranking RankAndCrowd(absl::Span<const double> objectives, int n_objectives,
                     absl::Span<const double> violations = {});

}  // namespace pumatune::ga

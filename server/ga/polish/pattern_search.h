#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace pumatune::ga::polish {

// The hybrid polish (MATLAB ga's HybridFcn): a generalised pattern search (Torczon, "On the
// convergence of pattern search algorithms", SIAM J. Optim. 7(1), 1997), as MATLAB
// patternsearch with PollMethod 'GPSPositiveBasis2N' and UseCompletePoll true, on genes
// normalised to the unit box u in [0, 1]^n. Its ask/tell form lets a caller evaluate each
// poll as one batch on remote workers.
//
// Iteration k, with center c_k, f_k = f(c_k) and mesh size D_k:
// - poll the 2n points P(c_k + D_k d) over the directions d in the fixed order
//   +e_1, ..., +e_n, -e_1, ..., -e_n (MATLAB's basis [I -I]), where P clips every coordinate
//   to [0, 1]. A projected point equal to c_k is not polled. Distinct axes change distinct
//   coordinates, so the remaining points are pairwise distinct;
// - the poll is complete (every point is evaluated, not MATLAB's default opportunistic stop at
//   the first improvement), so the outcome does not depend on the order in which the workers
//   finish. Its best point p (least f, ties to the lower index) succeeds if f(p) < f_k, a
//   strict decrease as MATLAB's GPS;
// - success: c_{k+1} = p, D_{k+1} = min(expansion * D_k, 1); failure: c_{k+1} = c_k,
//   D_{k+1} = contraction * D_k (MATLAB MeshExpansionFactor 2, MeshContractionFactor 0.5).
// It stops when D_{k+1} < mesh_tolerance (MATLAB MeshTolerance, default 1e-6) or when
// max_evaluations points have been evaluated. A poll never asks for more than the remaining
// budget: when fewer points remain than the poll holds, only its first `remaining` points in
// the order above are polled, and that partial poll is the last.
//
// With combined_search, each poll after the first begins with a search step (MATLAB
// patternsearch's SearchFcn; the search step of GPS, Audet and Dennis, SIAM J. Optim. 13(3),
// 2003): one extra point s_k, polled first. For every axis j on which poll k-1 found a strict
// decrease, its better point's move delta_j (ties to +e_j) is applied to c_k at once, except on
// the axis whose point became c_k:
//   s_k = P(c_k + sum_j delta_j e_j).
// It takes in one evaluation the descent a complete poll measured along each axis, where the
// poll alone moves one coordinate per 2n evaluations. s_k is left out when it equals c_k or a
// point of poll k; it competes with the poll's points for the strict decrease and, when it
// wins, the deltas of poll k apply again from it. Audet and Dennis's proof wants search points
// on the current mesh; s_k steps by D_{k-1} and is clipped, so, like the clipped poll, it is a
// heuristic beyond that proof. Only a failed poll, which s_k cannot cause, shrinks the mesh.
//
// MATLAB's ScaleMesh is implicit (the unit box is the scaled space); its StepTolerance,
// FunctionTolerance and MaxIterations stops are left out, the budget bounds the run.
struct PatternSearchOptions {
  // D_0 in unit-box units; 0 means 0.1. MATLAB's InitialMeshSize 1 would make the first polls
  // jump to the bounds of the box, whereas the polish starts from a GA optimum and only needs
  // a local search around it.
  double initial_mesh = 0.0;
  double expansion = 2.0;
  double contraction = 0.5;
  double mesh_tolerance = 1e-6;
  // The evaluation budget, > 0.
  int64_t max_evaluations = 0;
  // The search step above; false is MATLAB's default SearchFcn [] (poll only).
  bool combined_search = false;
};

// initial_mesh 0 or in (0, 1]; expansion finite and >= 1; contraction in (0, 1);
// mesh_tolerance in [2^-52, D_0] (from 2^-52 up, c +- D always moves a coordinate of c in
// [0, 1], so a poll is never empty); max_evaluations in [1, 2^53] (exact as a double in Pack).
// Each violation is INVALID_ARGUMENT naming the field, e.g.
// "polish.expansion must be >= 1, got 0.5".
absl::Status Validate(const PatternSearchOptions& options);

enum class PatternSearchStop {
  kRunning = 0,
  kMeshTolerance = 1,
  kMaxEvaluations = 2,
};

struct PatternSearchState {
  std::vector<double> center;  // c_k, in [0, 1]^n.
  double f_center = 0.0;       // f(c_k), finite.
  double mesh = 0.0;           // D_k.
  // s_k, polled before the axis points; empty when there is none.
  std::vector<double> search;
  int iteration = 0;        // Polls completed.
  int64_t evaluations = 0;  // Points polled so far.
  // The index, among the points of the last poll (s_k first when it was polled), of the one
  // that became c_k; -1 if the last poll failed or none ran yet.
  int accepted = -1;
  bool done = false;  // reason != kRunning.
  PatternSearchStop reason = PatternSearchStop::kRunning;
};

// c_0 = center (in [0, 1]^n, n >= 1) with fitness f_center (finite), D_0 = initial_mesh or
// 0.1. `options` must have passed Validate.
PatternSearchState StartPatternSearch(const PatternSearchOptions& options,
                                      absl::Span<const double> center, double f_center);

// The points to evaluate next, k x n row-major with 1 <= k <= min(2n + 1, remaining budget):
// s_k if there is one, then the axis points in the order above; empty when done.
std::vector<double> Poll(const PatternSearchOptions& options, const PatternSearchState& state);

// Takes exactly the points Poll(options, state) returned and their fitness f (finite, one per
// point, in order) and returns the next state. `state` must not be done.
PatternSearchState Advance(const PatternSearchOptions& options, const PatternSearchState& state,
                           absl::Span<const double> points, absl::Span<const double> f);

// The state as 2n + 6 doubles, every value exact (integers are below 2^53):
// [0, n) center, n f_center, n + 1 mesh, n + 2 iteration, n + 3 evaluations,
// n + 4 accepted, n + 5 reason (PatternSearchStop's value), [n + 6, 2n + 6) s_k, the center
// when there is none; done is reason != kRunning.
std::vector<double> Pack(const PatternSearchState& state);

// Inverse of Pack for n genes: INVALID_ARGUMENT unless n >= 1, packed.size() is 2n + 6 (or
// n + 6, the layout before s_k, read as no s_k), the center and s_k lie in [0, 1]^n, f_center
// is finite, mesh is in (0, 1] while running ([0, 1] once done), iteration, evaluations and
// accepted are integers in [0, 2^31), [0, 2^53] and [-1, 2n], and reason is a
// PatternSearchStop. Resume with the options the state was made with.
absl::StatusOr<PatternSearchState> Unpack(absl::Span<const double> packed, int n);

}  // namespace pumatune::ga::polish

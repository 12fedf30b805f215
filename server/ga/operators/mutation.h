#pragma once

#include "absl/types/span.h"
#include "server/ga/options.h"
#include "server/ga/random.h"

namespace pumatune::ga {

// Maximum number of gaussian draws for one gene under BoundHandling::kResample.
inline constexpr int kMaxResampleDraws = 10;

// Mirror reflection of x into [lb, ub], repeated for any overshoot: with w = ub - lb and
// d = |x - lb| mod 2w, the result is lb + min(d, 2w - d), a triangle wave of period 2w that is
// x itself inside [lb, ub]. lb == ub gives lb.
double ReflectIntoBounds(double x, double lb, double ub);

// SPEC 5.5, MATLAB mutationgaussian: x_j = parent_j + sigma_j * N(0, 1),
// sigma_j = scale * (1 - shrink * generation / generations) * (ub_j - lb_j). `generation` is
// the one being produced (1..G), as MATLAB's state.Generation, so with shrink = 1 the last
// generation's sigma is 0. A gene that leaves [lb_j, ub_j] is, by options.bounds:
// - kClip: clipped to the bound it crossed, as MATLAB (so children pile up on the bounds);
// - kReflect: ReflectIntoBounds(x_j, lb_j, ub_j);
// - kResample: redrawn, x_j = parent_j + sigma_j * N(0, 1), until it lies in [lb_j, ub_j], at
//   most kMaxResampleDraws draws in all; if none does, lb_j + U[0, 1) * (ub_j - lb_j).
// Every draw comes from `stream` in order, so the same stream gives the same child bit for bit.
void GaussianMutation(absl::Span<const double> parent, absl::Span<const double> lb,
                      absl::Span<const double> ub, const MutationOptions& options, int generation,
                      int generations, Stream& stream, absl::Span<double> child);

// MATLAB mutationadaptfeasible's step-size rule, per island: 1 up to generation 2, then
// times 4 (at most 1) if the island's best improved between the two previous generations,
// else divided by 4 (at least sqrt(eps)).
double AdaptiveStepSize(double step_size, int generation, double best_previous,
                        double best_before_previous);

// MATLAB mutationadaptfeasible for bound constraints, simplified, in z = (x - lb) / (ub - lb)
// over the genes with ub > lb (the others are fixed):
// draw a MADS (LTMADS, Audet & Dennis 2006) basis B with p = round(1 / sqrt(step_size)):
// lower-triangular, diagonal +-p, entries below it uniform integers in [-(p - 1), p - 1], rows
// and columns randomly permuted; add the tangent cone +-e_j of every bound the parent touches;
// try the directions {B, -B, cone, -cone} in random order and keep the first trial
// z + step_size * d inside [0, 1]^n. If none is feasible the child is the parent. MATLAB's
// linear-constraint machinery (QR of active constraints, TolCon) is left out.
void AdaptiveFeasibleMutation(absl::Span<const double> parent, absl::Span<const double> lb,
                              absl::Span<const double> ub, double step_size, Stream& stream,
                              absl::Span<double> child);

}  // namespace pumatune::ga

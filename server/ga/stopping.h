#pragma once

#include <optional>

#include "absl/types/span.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"
#include "server/ga/stop_reason.h"

namespace pumatune::ga {

// MATLAB ga's stall test (gaunc isItTimeToStop), W = stall_generations, on the best score per
// generation f_0..f_g: once g > W, with the window f_{g-W}..f_g,
//   change = (1 / W) * sum_{i=1..W} 0.5^(W - i) * |f_{g-W+i} - f_{g-W+i-1}| / d_i
// and the run has stalled when change <= function_tolerance. StallTest::kMatlab divides by
// d_i = |f_{g-W+i-1}| + 1, which is an absolute test for |f| << 1 (J ~ 1e-4 with tolerance 1e-6
// stops while J still falls by 1 % per generation); kRelative divides by d_i = |f_{g-W+i-1}|,
// a term with f_{g-W+i} = f_{g-W+i-1} counting 0 even at f = 0.
bool Stalled(absl::Span<const double> best_history, const StoppingOptions& options);

// The first reason that holds, in the order cancelled, fitness limit, generations, max
// evaluations, stall, wall time; std::nullopt to go on.
std::optional<StopReason> CheckStop(const StoppingOptions& options, const State& state,
                                    bool cancelled);

}  // namespace pumatune::ga

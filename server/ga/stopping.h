#pragma once

#include <optional>
#include <string_view>

#include "absl/types/span.h"
#include "server/ga/options.h"
#include "server/ga/population/state.h"

namespace pumatune::ga {

enum class StopReason {
  kCancelled,
  kFitnessLimit,
  kGenerations,
  kStallGenerations,
  kTimeLimit,
};

std::string_view StopReasonName(StopReason reason);

// MATLAB ga's stall test (gaunc isItTimeToStop), W = stall_generations, on the best score per
// generation f_0..f_g: once g > W, with the window f_{g-W}..f_g,
//   change = (1 / W) * sum_{i=1..W} 0.5^(W - i) * |f_{g-W+i} - f_{g-W+i-1}| / (|f_{g-W+i-1}| + 1)
// and the run has stalled when change <= function_tolerance.
bool Stalled(absl::Span<const double> best_history, int stall_generations,
             double function_tolerance);

// The first reason that holds, in the order cancelled, fitness limit, generations, stall,
// wall time; std::nullopt to go on.
std::optional<StopReason> CheckStop(const StoppingOptions& options, const State& state,
                                    bool cancelled);

}  // namespace pumatune::ga

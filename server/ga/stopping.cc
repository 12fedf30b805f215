#include "server/ga/stopping.h"

#include <cmath>

namespace pumatune::ga {

bool Stalled(absl::Span<const double> best_history, const StoppingOptions& options) {
  const int w = options.stall_generations;
  const int g = static_cast<int>(best_history.size()) - 1;
  if (g <= w) return false;
  double change = 0.0;
  for (int i = 1; i <= w; ++i) {
    const double prev = best_history[g - w + i - 1];
    const double cur = best_history[g - w + i];
    const double delta = std::abs(cur - prev);
    if (delta == 0.0) continue;
    const double scale =
        options.stall_test == StallTest::kMatlab ? std::abs(prev) + 1.0 : std::abs(prev);
    change += std::pow(0.5, w - i) * delta / scale;
  }
  return change / w <= options.function_tolerance;
}

std::optional<StopReason> CheckStop(const StoppingOptions& options, const State& state,
                                    bool cancelled) {
  if (cancelled) return StopReason::kCancelled;
  if (!state.best_history.empty() && state.best_history.back() <= options.fitness_limit) {
    return StopReason::kFitnessLimit;
  }
  if (state.generation >= options.generations) return StopReason::kGenerations;
  if (options.max_evaluations > 0 && state.evaluations >= options.max_evaluations) {
    return StopReason::kMaxEvaluations;
  }
  if (Stalled(state.best_history, options)) {
    return StopReason::kStallGenerations;
  }
  if (state.elapsed >= options.max_time) return StopReason::kTimeLimit;
  return std::nullopt;
}

}  // namespace pumatune::ga

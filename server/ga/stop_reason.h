#pragma once

#include <string_view>

namespace pumatune::ga {

// Why a run ended (SPEC 5 Stopping).
enum class StopReason {
  kCancelled,
  kFitnessLimit,
  kGenerations,
  kStallGenerations,
  kTimeLimit,
  kMaxEvaluations,  // Last: the polish state stores the reason as its number.
};

std::string_view StopReasonName(StopReason reason);

}  // namespace pumatune::ga

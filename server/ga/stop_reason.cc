#include "server/ga/stop_reason.h"

namespace pumatune::ga {

std::string_view StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kCancelled:
      return "cancelled";
    case StopReason::kFitnessLimit:
      return "fitness limit";
    case StopReason::kGenerations:
      return "generations";
    case StopReason::kStallGenerations:
      return "stall generations";
    case StopReason::kTimeLimit:
      return "time limit";
    case StopReason::kMaxEvaluations:
      return "max evaluations";
  }
  return "unknown";
}

}  // namespace pumatune::ga

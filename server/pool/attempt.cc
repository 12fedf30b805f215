#include "server/pool/attempt.h"

namespace pumatune::server {

const char* AttemptOutcomeName(AttemptOutcome outcome) {
  switch (outcome) {
    case AttemptOutcome::kOk:
      return "OK";
    case AttemptOutcome::kDeadline:
      return "DEADLINE";
    case AttemptOutcome::kDisconnected:
      return "DISCONNECTED";
    case AttemptOutcome::kLate:
      return "LATE";
    case AttemptOutcome::kError:
      return "ERROR";
    case AttemptOutcome::kRejected:
      return "REJECTED";
  }
  return "OK";
}

}  // namespace pumatune::server

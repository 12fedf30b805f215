#include "server/pool/attempt.h"

namespace pumatune::server {

const char* AttemptOutcomeName(AttemptOutcome outcome) {
  switch (outcome) {
    case AttemptOutcome::kOk:
      return "ok";
    case AttemptOutcome::kDeadline:
      return "deadline";
    case AttemptOutcome::kDisconnected:
      return "disconnected";
    case AttemptOutcome::kLate:
      return "late";
    case AttemptOutcome::kError:
      return "error";
  }
  return "ok";
}

}  // namespace pumatune::server

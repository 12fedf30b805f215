// A TCP port on 127.0.0.1 that was free a moment ago, for a server that must come back on the same
// port after a restart.
#pragma once

#include "absl/status/statusor.h"

namespace pumatune::integration {

// Binds 127.0.0.1:0, reads the port the kernel chose, and closes the socket.
absl::StatusOr<int> FreePort();

}  // namespace pumatune::integration

// Text that users read back in tables and terminals (job names, cancel reasons): printable UTF-8
// of bounded size, so that a stored string can neither rewrite a screen (ESC, CR, NUL) nor fake
// a row (newline).
#pragma once

#include <cstddef>
#include <string>

#include "absl/strings/string_view.h"

namespace pumatune::server {

// Empty if `text` is at most `max_bytes` of valid UTF-8 with no control character (C0, DEL, C1);
// else why not, e.g. "must be printable text, got control character U+001B at byte 4".
std::string WhyNotPrintable(absl::string_view text, size_t max_bytes);

}  // namespace pumatune::server

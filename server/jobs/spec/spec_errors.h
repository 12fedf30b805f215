// The INVALID_ARGUMENT errors of a rejected JobSpec: "spec.<field>: <reason>".
#pragma once

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"

namespace pumatune::server {

inline absl::Status Invalid(absl::string_view field, absl::string_view reason) {
  return absl::InvalidArgumentError(absl::StrCat("spec.", field, ": ", reason));
}

// Finite and in [lo, hi].
inline absl::Status CheckRange(absl::string_view field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    return Invalid(field, absl::StrFormat("must be in [%g, %g], got %g", lo, hi, value));
  }
  return absl::OkStatus();
}

}  // namespace pumatune::server

#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace pumatune::store {

// Doubles as a blob of 8-byte little-endian IEEE 754 values, bit for bit (NaN payloads and -0
// included). In sqlite3 a genome of n genes is a blob of length 8 n.
std::string EncodeDoubles(absl::Span<const double> values);

// INVALID_ARGUMENT when the length is not a multiple of 8.
absl::StatusOr<std::vector<double>> DecodeDoubles(absl::string_view blob);

}  // namespace pumatune::store

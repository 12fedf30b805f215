// The check that the unpackers of the engine's stored states (cmaes::Unpack, polish::Unpack,
// UnpackPolish) apply to every integer they read back from a vector of doubles.
#pragma once

#include <cmath>

namespace pumatune::ga {

// Integers up to 2^53 are exact as doubles (IEEE 754 binary64 has a 53-bit significand).
inline constexpr double kMaxExactInteger = 9007199254740992.0;

// v is a whole number in [lo, hi]; false for NaN and infinities.
inline bool IsWholeIn(double v, double lo, double hi) {
  return std::isfinite(v) && v == std::trunc(v) && v >= lo && v <= hi;
}

}  // namespace pumatune::ga

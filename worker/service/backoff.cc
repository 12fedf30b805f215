#include "worker/service/backoff.h"

#include <algorithm>
#include <cmath>

namespace pumatune::worker {
namespace {

// SplitMix64 (Steele, Lea & Flood 2014): a well-mixed 64-bit value from a counter.
uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

double Backoff::Next() {
  const double base = std::min(
      max_, initial_ * std::ldexp(1.0, static_cast<int>(std::min<uint64_t>(attempt_, 62))));
  const double u = static_cast<double>(SplitMix64(seed_ ^ attempt_) >> 11) * 0x1.0p-53;  // [0, 1)
  ++attempt_;
  return std::min(max_, base * (0.8 + 0.4 * u));
}

}  // namespace pumatune::worker

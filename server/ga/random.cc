#include "server/ga/random.h"

#include <cassert>
#include <cmath>
#include <utility>

namespace pumatune::ga {
namespace {

constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

// SplitMix64 finaliser (Steele, Lea, Flood 2014).
uint64_t Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

Stream::Stream(uint64_t seed, int island, int generation, Purpose purpose) {
  uint64_t key = Mix(seed + kGolden);
  key = Mix(key ^ (static_cast<uint64_t>(island) + kGolden));
  key = Mix(key ^ (static_cast<uint64_t>(generation) + 2 * kGolden));
  key = Mix(key ^ (static_cast<uint64_t>(purpose) + 3 * kGolden));
  counter_ = key;
}

uint64_t Stream::NextU64() {
  counter_ += kGolden;
  return Mix(counter_);
}

double Stream::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double Stream::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

uint64_t Stream::Below(uint64_t n) {
  assert(n >= 1);
  const uint64_t threshold = (0 - n) % n;
  uint64_t r;
  do {
    r = NextU64();
  } while (r < threshold);
  return r % n;
}

void Shuffle(absl::Span<int> values, Stream& stream) {
  for (size_t i = values.size(); i > 1; --i) {
    std::swap(values[i - 1], values[stream.Below(i)]);
  }
}

}  // namespace pumatune::ga

// Random states for the model identity tests.
#pragma once

#include <random>

#include "worker/robot/types.h"

namespace pumatune::testing {

// Uniform in [−scale, scale] per joint, from a seeded generator.
inline robot::Vector6 RandomVector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  robot::Vector6 v;
  for (int i = 0; i < robot::kDof; ++i) v[i] = u(rng);
  return v;
}

}  // namespace pumatune::testing

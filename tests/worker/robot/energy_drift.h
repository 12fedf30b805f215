// A test helper: the largest drift of E = T + U along an RK4 integration of the unforced
// frictionless chain, for the energy-conservation checks of robot_test and variant_test.
#pragma once

#include <algorithm>
#include <cmath>

#include "worker/robot/data.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/model.h"

namespace pumatune::robot::test_support {

// Integrates (q, qd) with tau = 0 by classical RK4 of step dt for `steps` steps, and returns
// max |E(t) − E(0)| over every 1000th step, J; q and qd end at the final state.
inline double MaxEnergyDrift(const Model& model, Data& data, Vector6& q, Vector6& qd, double dt,
                             int steps) {
  const auto energy = [&](const Vector6& q_, const Vector6& qd_) {
    return KineticEnergy(model, data, q_, qd_) + PotentialEnergy(model, data, q_);
  };
  const auto f = [&](const Vector6& q_, const Vector6& qd_) {
    return ForwardDynamics(model, data, q_, qd_, Vector6::Zero());
  };
  const double E0 = energy(q, qd);
  double drift = 0;
  for (int k = 0; k < steps; ++k) {
    const Vector6 a1 = f(q, qd);
    const Vector6 v1 = qd;
    const Vector6 v2 = qd + 0.5 * dt * a1;
    const Vector6 a2 = f(q + 0.5 * dt * v1, v2);
    const Vector6 v3 = qd + 0.5 * dt * a2;
    const Vector6 a3 = f(q + 0.5 * dt * v2, v3);
    const Vector6 v4 = qd + dt * a3;
    const Vector6 a4 = f(q + dt * v3, v4);
    q += dt / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
    qd += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    if (k % 1000 == 999) drift = std::max(drift, std::abs(energy(q, qd) - E0));
  }
  return drift;
}

}  // namespace pumatune::robot::test_support

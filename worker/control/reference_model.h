// The MRAC reference model (paper eqs. 17, 18, 29, 30; SPEC 2): per joint i,
//   ẍm + 2 ζ ω ẋm + ω² xm = ω² θd,
// with ζ = 0.95 and ω = 10 rad/s by default, and the solution P of the Lyapunov equation
// Amᵀ P + P Am = −I for Am = [[0, 1], [−ω², −2ζω]] (eqs. 20–22) that weights the adaptive error.
#pragma once

#include "worker/robot/types.h"

namespace pumatune::control {

using robot::Vector6;

struct ReferenceModel {
  Vector6 zeta = Vector6::Constant(0.95);   // damping ratio
  Vector6 omega = Vector6::Constant(10.0);  // natural frequency, rad/s

  // ẍm for the state (xm, ẋm) driven by θd.
  Vector6 Acceleration(const Vector6& xm, const Vector6& xmd, const Vector6& theta_d) const {
    return omega.cwiseProduct(omega).cwiseProduct(theta_d - xm) -
           2.0 * zeta.cwiseProduct(omega).cwiseProduct(xmd);
  }

  // P entries of Amᵀ P + P Am = −I used by r = Bᵀ P [e; ė] = p12 e + p22 ė, B = [0; 1]:
  // p12 = 1 / (2ω²), p22 = (2 p12 + 1) / (4ζω).
  Vector6 P12() const { return (2.0 * omega.cwiseProduct(omega)).cwiseInverse(); }
  Vector6 P22() const { return (2.0 * P12().array() + 1.0) / (4.0 * zeta.array() * omega.array()); }
};

// The analytic response of one joint's reference model to a step of height `step` at t = 0 from
// rest, for ζ < 1: xm(t) = step · (1 − e^(−ζωt) (cos ωd t + ζ/√(1−ζ²) sin ωd t)), ωd = ω√(1−ζ²).
double ReferenceStepResponse(double zeta, double omega, double step, double t);

}  // namespace pumatune::control

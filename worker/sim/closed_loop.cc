#include "worker/sim/closed_loop.h"

#include "worker/robot/dynamics.h"

namespace pumatune::sim {

using robot::kDof;
using robot::Matrix6;

ClosedLoop::ClosedLoop(const robot::Model& model, const Scenario& scenario,
                       const control::MracGains& gains, const control::ReferenceModel& reference,
                       FitnessReference fitness_reference)
    : model_(model),
      scenario_(scenario),
      gains_(gains),
      reference_(reference),
      fitness_reference_(fitness_reference),
      full_(gains.parameterization == control::Parameterization::kFull),
      size_(kGainIntegrals + kGainCount * kDof * (full_ ? kDof : 1)),
      tau_limit_(scenario.actuators.Limits(model)),
      p12_(reference.P12()),
      p22_(reference.P22()) {}

State ClosedLoop::Initial() const {
  State x = State::Zero(size_);
  x.segment<kDof>(kQ) = scenario_.q0;
  x.segment<kDof>(kQd) = scenario_.qd0;
  x.segment<kDof>(kXm) = scenario_.q0;
  return x;
}

void ClosedLoop::Derivative(double t, const State& x, State& xdot, Signals* signals) {
  xdot.resize(size_);
  const auto q = x.segment<kDof>(kQ);
  const auto qd = x.segment<kDof>(kQd);
  const auto xm = x.segment<kDof>(kXm);
  const auto xmd = x.segment<kDof>(kXmd);
  const Desired d = scenario_.trajectory->At(t);

  // Tracking error (eq. 10), adaptive error (eq. 19) and the weighted error r = Bᵀ P [e; ė].
  const Vector6 eps = d.theta - q;
  const Vector6 eps_d = d.theta_d - qd;
  const Vector6 r = p12_.cwiseProduct(xm - q) + p22_.cwiseProduct(xmd - qd);

  // The signals each gain multiplies in the control law (eq. 13), in GainIndex order.
  const std::array<const Vector6*, kGainCount> s = {&eps, &eps_d, &d.theta, &d.theta_d,
                                                    &d.theta_dd};
  Vector6 tau_cmd = Vector6::Zero();
  std::array<Vector6, kGainCount> gain_diag;
  for (int k = 0; k < kGainCount; ++k) {
    const double rate = gains_.rate[k];
    if (full_) {
      // K(t) = K(0) + rate ∫ r sᵀ dt; d/dt ∫ r sᵀ dt = r sᵀ.
      const Eigen::Map<const Matrix6> integral(x.data() + kGainIntegrals + k * kDof * kDof);
      const Matrix6 K = gains_.initial[k] + rate * integral;
      tau_cmd += K * *s[k];
      gain_diag[k] = K.diagonal();
      Eigen::Map<Matrix6>(xdot.data() + kGainIntegrals + k * kDof * kDof) = r * s[k]->transpose();
    } else {
      // K_i(t) = K_i(0) + rate ∫ r_i s_i dt, per joint.
      const Vector6 K =
          gains_.initial[k].diagonal() + rate * x.segment<kDof>(kGainIntegrals + k * kDof);
      tau_cmd += K.cwiseProduct(*s[k]);
      gain_diag[k] = K;
      xdot.segment<kDof>(kGainIntegrals + k * kDof) = r.cwiseProduct(*s[k]);
    }
  }

  // Saturation clips the commanded torque; the controller states integrate regardless (SPEC 2).
  const Vector6 tau = tau_cmd.cwiseMax(-tau_limit_).cwiseMin(tau_limit_);
  robot::Wrench f_ext;
  for (const Disturbance& dist : scenario_.disturbances) {
    if (t >= dist.t_start && t < dist.t_end) {
      f_ext.force += dist.wrench.force;
      f_ext.moment += dist.wrench.moment;
    }
  }
  const Vector6& qdd = robot::ForwardDynamics(model_, data_, q, qd, tau, f_ext);

  const Vector6 error =
      (fitness_reference_ == FitnessReference::kReferenceModel ? Vector6(xm) : d.theta) - q;
  xdot.segment<kDof>(kQ) = qd;
  xdot.segment<kDof>(kQd) = qdd;
  xdot.segment<kDof>(kXm) = xmd;
  xdot.segment<kDof>(kXmd) = reference_.Acceleration(xm, xmd, d.theta);
  xdot[kCost] = error.squaredNorm();

  if (signals != nullptr) {
    signals->desired = d;
    signals->tau_cmd = tau_cmd;
    signals->tau = tau;
    signals->error = error;
    signals->gain_diag = gain_diag;
  }
}

}  // namespace pumatune::sim

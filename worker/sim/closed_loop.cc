#include "worker/sim/closed_loop.h"

#include <cmath>
#include <limits>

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
      limited_((tau_limit_.array() < std::numeric_limits<double>::infinity()).any()),
      p12_(reference.P12()),
      p22_(reference.P22()),
      t_piece_(std::numeric_limits<double>::quiet_NaN()) {}

State ClosedLoop::Initial() const {
  State x = State::Zero(size_);
  x.segment<kDof>(kQ) = scenario_.q0;
  x.segment<kDof>(kQd) = scenario_.qd0;
  x.segment<kDof>(kXm) = scenario_.q0;
  return x;
}

SaturationModes ClosedLoop::ClipModes(const Vector6& tau_cmd) const {
  SaturationModes modes{};
  for (int i = 0; i < kDof; ++i) {
    if (tau_cmd[i] > tau_limit_[i]) modes[i] = 1;
    if (tau_cmd[i] < -tau_limit_[i]) modes[i] = -1;
  }
  return modes;
}

void ClosedLoop::Law(double t, const State& x, Signals& s, State* xdot) const {
  const auto q = x.segment<kDof>(kQ);
  const auto qd = x.segment<kDof>(kQd);
  const auto xm = x.segment<kDof>(kXm);
  const auto xmd = x.segment<kDof>(kXmd);
  s.desired = scenario_.trajectory->Evaluate(t, Piece(t));
  const Desired& d = s.desired;

  // Tracking error (eq. 10), adaptive error (eq. 19) and the weighted error r = Bᵀ P [e; ė].
  const Vector6 eps = d.theta - q;
  const Vector6 eps_d = d.theta_d - qd;
  const Vector6 r = p12_.cwiseProduct(xm - q) + p22_.cwiseProduct(xmd - qd);

  // The signals each gain multiplies in the control law (eq. 13), in GainIndex order.
  const std::array<const Vector6*, kGainCount> signal = {&eps, &eps_d, &d.theta, &d.theta_d,
                                                         &d.theta_dd};
  s.tau_cmd.setZero();
  for (int k = 0; k < kGainCount; ++k) {
    const double rate = gains_.rate[k];
    if (full_) {
      // K(t) = K(0) + rate ∫ r sᵀ dt; d/dt ∫ r sᵀ dt = r sᵀ.
      const Eigen::Map<const Matrix6> integral(x.data() + kGainIntegrals + k * kDof * kDof);
      const Matrix6 K = gains_.initial[k] + rate * integral;
      s.tau_cmd += K * *signal[k];
      s.gain_diag[k] = K.diagonal();
      if (xdot != nullptr) {
        Eigen::Map<Matrix6>(xdot->data() + kGainIntegrals + k * kDof * kDof) =
            r * signal[k]->transpose();
      }
    } else {
      // K_i(t) = K_i(0) + rate ∫ r_i s_i dt, per joint.
      const Vector6 K =
          gains_.initial[k].diagonal() + rate * x.segment<kDof>(kGainIntegrals + k * kDof);
      s.tau_cmd += K.cwiseProduct(*signal[k]);
      s.gain_diag[k] = K;
      if (xdot != nullptr) {
        xdot->segment<kDof>(kGainIntegrals + k * kDof) = r.cwiseProduct(*signal[k]);
      }
    }
  }

  // Saturation clips the commanded torque; the controller states integrate regardless (SPEC 2).
  if (modes_ == nullptr) {
    s.tau = s.tau_cmd.cwiseMax(-tau_limit_).cwiseMin(tau_limit_);
  } else {
    for (int i = 0; i < kDof; ++i) {
      s.tau[i] = (*modes_)[i] == 0 ? s.tau_cmd[i] : (*modes_)[i] * tau_limit_[i];
    }
  }
  s.error = (fitness_reference_ == FitnessReference::kReferenceModel ? Vector6(xm) : d.theta) - q;
}

void ClosedLoop::Control(double t, const State& x, Signals& signals) const {
  Law(t, x, signals, nullptr);
}

void ClosedLoop::Derivative(double t, const State& x, State& xdot, Signals* signals) {
  xdot.resize(size_);
  Signals& s = signals != nullptr ? *signals : signals_;
  Law(t, x, s, &xdot);

  const double t_piece = Piece(t);
  robot::Wrench f_ext;
  for (const Disturbance& dist : scenario_.disturbances) {
    if (t_piece >= dist.t_start && t_piece < dist.t_end) {
      f_ext.force += dist.wrench.force;
      f_ext.moment += dist.wrench.moment;
    }
  }
  const auto q = x.segment<kDof>(kQ);
  const auto qd = x.segment<kDof>(kQd);
  const auto xm = x.segment<kDof>(kXm);
  const auto xmd = x.segment<kDof>(kXmd);
  const Vector6& qdd = robot::ForwardDynamics(model_, data_, q, qd, s.tau, f_ext);

  xdot.segment<kDof>(kQ) = qd;
  xdot.segment<kDof>(kQd) = qdd;
  xdot.segment<kDof>(kXm) = xmd;
  xdot.segment<kDof>(kXmd) = reference_.Acceleration(xm, xmd, s.desired.theta);
  xdot[kCost] = s.error.squaredNorm();
}

}  // namespace pumatune::sim

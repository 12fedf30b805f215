#include "worker/sim/closed_loop.h"

#include <cmath>
#include <limits>

#include "worker/robot/dynamics.h"

namespace pumatune::sim {

using robot::kDof;
using robot::Matrix6;

namespace {

// Projection's test: K on or past a bound of [lo, hi] with K̇ pointing further out.
bool Outward(double K, double K_dot, double lo, double hi) {
  return (K <= lo && K_dot < 0) || (K >= hi && K_dot > 0);
}

}  // namespace

ClosedLoop::ClosedLoop(const robot::Model& model, const Scenario& scenario,
                       const control::MracGains& gains, const SimOptions& options)
    : model_(model),
      scenario_(scenario),
      gains_(gains),
      options_(options),
      full_(gains.parameterization == control::Parameterization::kFull),
      size_(kGainIntegrals + kGainCount * kDof * (full_ ? kDof : 1)),
      tau_limit_(scenario.actuators.Limits(model)),
      tau_norm_(scenario.actuators.Scale(model)),
      limited_((tau_limit_.array() < std::numeric_limits<double>::infinity()).any()),
      p12_(options.reference.P12()),
      p22_(options.reference.P22()),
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
  const control::AdaptationOptions& adapt = options_.adaptation;
  s.tau_cmd.setZero();
  for (int k = 0; k < kGainCount; ++k) {
    const double rate = gains_.rate[k];
    if (full_) {
      // K(t) = K(0) + rate ∫ r sᵀ dt, its diagonal in the projection's box (adaptation.h).
      const Eigen::Map<const Matrix6> integral(x.data() + kGainIntegrals + k * kDof * kDof);
      Matrix6 K = gains_.initial[k] + rate * integral;
      if (adapt.project) {
        K.diagonal() = K.diagonal().cwiseMax(adapt.lo[k]).cwiseMin(adapt.hi[k]);
      }
      s.tau_cmd += K * *signal[k];
      s.gain_diag[k] = K.diagonal();
    } else {
      // K_i(t) = K_i(0) + rate ∫ r_i s_i dt, per joint, in the projection's box.
      Vector6 K = gains_.initial[k].diagonal() + rate * x.segment<kDof>(kGainIntegrals + k * kDof);
      if (adapt.project) K = K.cwiseMax(adapt.lo[k]).cwiseMin(adapt.hi[k]);
      s.tau_cmd += K.cwiseProduct(*signal[k]);
      s.gain_diag[k] = K;
    }
  }

  // Saturation clips the commanded torque (SPEC 2).
  if (modes_ == nullptr) {
    s.tau = s.tau_cmd.cwiseMax(-tau_limit_).cwiseMin(tau_limit_);
  } else {
    for (int i = 0; i < kDof; ++i) {
      s.tau[i] = (*modes_)[i] == 0 ? s.tau_cmd[i] : (*modes_)[i] * tau_limit_[i];
    }
  }
  if (xdot != nullptr) GainDerivatives(x, r, signal, s, *xdot);
  s.error =
      (options_.fitness_reference == FitnessReference::kReferenceModel ? Vector6(xm) : d.theta) - q;
}

void ClosedLoop::GainDerivatives(const State& x, const Vector6& r,
                                 const std::array<const Vector6*, kGainCount>& signal,
                                 const Signals& s, State& xdot) const {
  const control::AdaptationOptions& adapt = options_.adaptation;
  // Anti-windup: joint i's row of İ scaled by τ_i / τ_cmd,i (adaptation.h).
  Vector6 adapting = Vector6::Ones();
  if (adapt.freeze_on_saturation) {
    for (int i = 0; i < kDof; ++i) {
      if (s.tau[i] != s.tau_cmd[i]) adapting[i] = s.tau[i] / s.tau_cmd[i];
    }
  }
  const Vector6 r_adapting = r.cwiseProduct(adapting);
  for (int k = 0; k < kGainCount; ++k) {
    const double rate = gains_.rate[k];
    // İ = r sᵀ − σ I (eq. 26 with σ-modification).
    if (full_) {
      const int at = kGainIntegrals + k * kDof * kDof;
      Eigen::Map<Matrix6> dI(xdot.data() + at);
      dI = r_adapting * signal[k]->transpose() -
           adapt.sigma * Eigen::Map<const Matrix6>(x.data() + at);
      if (adapt.project) {
        const Vector6 K = gains_.initial[k].diagonal() +
                          rate * Eigen::Map<const Matrix6>(x.data() + at).diagonal();
        for (int i = 0; i < kDof; ++i) {
          if (Outward(K[i], rate * dI(i, i), adapt.lo[k], adapt.hi[k])) dI(i, i) = 0;
        }
      }
    } else {
      const int at = kGainIntegrals + k * kDof;
      auto dI = xdot.segment<kDof>(at);
      dI = r_adapting.cwiseProduct(*signal[k]) - adapt.sigma * x.segment<kDof>(at);
      if (adapt.project) {
        const Vector6 K = gains_.initial[k].diagonal() + rate * x.segment<kDof>(at);
        for (int i = 0; i < kDof; ++i) {
          if (Outward(K[i], rate * dI[i], adapt.lo[k], adapt.hi[k])) dI[i] = 0;
        }
      }
    }
  }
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
  xdot.segment<kDof>(kXmd) = options_.reference.Acceleration(xm, xmd, s.desired.theta);
  xdot[kCost] = s.error.squaredNorm();
  // The effort integrand ‖τ ⊘ τmax‖² of the applied torque (objective.h).
  xdot[kEffort] = s.tau.cwiseQuotient(tau_norm_).squaredNorm();
}

}  // namespace pumatune::sim

#include "worker/sim/dopri5.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pumatune::sim {
namespace {

// Butcher tableau of DOPRI5 (HNW Table 5.2).
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
// The 5th-order weights b (the last row, FSAL: stage 7 is evaluated at x₁).
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                 a76 = 11.0 / 84;
// e = b − b̂: the error estimate x₁ − x̂₁ = h Σ e_i k_i.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
// Dense output (HNW eq. 5.7, DOPRI5's d coefficients).
constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                 d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                 d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;

// Σ_i (v_i / s_i)² over the components with a finite s_i, and their count.
double WeightedMeanSquare(const State& v, const State& scale, int& counted) {
  double sum = 0;
  counted = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(scale[i])) continue;
    const double r = v[i] / scale[i];
    sum += r * r;
    ++counted;
  }
  return sum;
}

}  // namespace

void Dopri5::Reset(double t, const State& x, const State& xdot) {
  t_ = t;
  x_ = x;
  k1_ = xdot;
  dense_ready_ = false;
  const Eigen::Index n = x.size();
  for (State* s : {&x1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &tmp_, &r1_, &r2_, &r3_, &r4_, &r5_}) {
    s->setZero(n);
  }
}

double Dopri5::Trial(Rhs f, double h, const State& atol, double rtol) {
  const double t = t_;
  t0_ = t;
  h_ = h;
  dense_ready_ = false;
  tmp_ = x_ + h * a21 * k1_;
  f(t + c2 * h, tmp_, k2_);
  tmp_ = x_ + h * (a31 * k1_ + a32 * k2_);
  f(t + c3 * h, tmp_, k3_);
  tmp_ = x_ + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
  f(t + c4 * h, tmp_, k4_);
  tmp_ = x_ + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
  f(t + c5 * h, tmp_, k5_);
  tmp_ = x_ + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
  f(t + h, tmp_, k6_);
  x1_ = x_ + h * (a71 * k1_ + a73 * k3_ + a74 * k4_ + a75 * k5_ + a76 * k6_);
  f(t + h, x1_, k7_);
  // Error estimate and its scaled norm (SPEC 9).
  tmp_ = h * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
  State& scale = k2_;  // k2 is not needed after x₁: reuse it as the scale
  scale = atol.array() + rtol * x_.cwiseAbs().cwiseMax(x1_.cwiseAbs()).array();
  int counted = 0;
  const double sum = WeightedMeanSquare(tmp_, scale, counted);
  if (!x1_.allFinite()) return std::numeric_limits<double>::infinity();
  return counted == 0 ? 0.0 : std::sqrt(sum / counted);
}

void Dopri5::PrepareDense() {
  if (dense_ready_) return;
  // HNW's rcont1..5 (DOPRI5): x(t₀ + θh) = r1 + θ (r2 + (1 − θ)(r3 + θ (r4 + (1 − θ) r5))).
  // k2 is the error scale now; the dense output does not use it.
  r1_ = x_;
  r2_ = x1_ - x_;
  r3_ = h_ * k1_ - r2_;
  r4_ = r2_ - h_ * k7_ - r3_;
  r5_ = h_ * (d1 * k1_ + d3 * k3_ + d4 * k4_ + d5 * k5_ + d6 * k6_ + d7 * k7_);
  dense_ready_ = true;
}

void Dopri5::DenseAt(double tau, State& out) {
  PrepareDense();
  const double theta = (tau - t0_) / h_, theta1 = 1 - theta;
  out = r1_ + theta * (r2_ + theta1 * (r3_ + theta * (r4_ + theta1 * r5_)));
}

void Dopri5::Accept() {
  PrepareDense();
  t_ = t0_ + h_;
  x_ = x1_;
  k1_ = k7_;
}

double StepController::Next(double h, double err, bool accepted) {
  constexpr double kBeta = 0.04, kSafety = 0.9;
  constexpr double kExpo = 0.2 - 0.75 * kBeta;
  constexpr double kMinFactor = 0.2, kMaxFactor = 10.0;
  if (!std::isfinite(err)) {
    rejected_ = true;
    return h * kMinFactor;
  }
  const double fac11 = std::pow(std::max(err, 1e-300), kExpo);
  if (accepted) {
    double factor =
        std::clamp(kSafety * std::pow(err_prev_, kBeta) / fac11, kMinFactor, kMaxFactor);
    if (rejected_) factor = std::min(factor, 1.0);
    err_prev_ = std::max(err, 1e-4);
    rejected_ = false;
    return h * factor;
  }
  rejected_ = true;
  return h * std::max(kMinFactor, kSafety / fac11);
}

double InitialStep(Rhs f, double t, const State& x, const State& xdot, const State& atol,
                   double rtol, double h_max, State& work1, State& work2) {
  // HNW II.4, "Starting step size": d0 = ‖x₀‖, d1 = ‖f₀‖, h₀ = 0.01 d0/d1; one Euler step gives
  // d2 ≈ ‖f'‖; h₁ = (0.01 / max(d1, d2))^(1/5); h = min(100 h₀, h₁).
  work1 = atol.array() + rtol * x.cwiseAbs().array();
  int counted = 0;
  const double d0 = std::sqrt(WeightedMeanSquare(x, work1, counted) / std::max(counted, 1));
  const double d1 = std::sqrt(WeightedMeanSquare(xdot, work1, counted) / std::max(counted, 1));
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, h_max);
  const State euler = x + h0 * xdot;
  f(t + h0, euler, work2);
  work2 -= xdot;
  const double d2 =
      std::sqrt(WeightedMeanSquare(work2, work1, counted) / std::max(counted, 1)) / h0;
  const double dmax = std::max(d1, d2);
  const double h1 = dmax <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dmax, 0.2);
  return std::min({100 * h0, h1, h_max});
}

}  // namespace pumatune::sim

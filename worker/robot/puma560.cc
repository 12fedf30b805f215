#include "worker/robot/puma560.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "worker/robot/closed_form/puma560_closed_form.h"

namespace pumatune::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Table 4 of the paper (AKB): gear ratio, maximum torque (N·m), break-away torque (N·m).
constexpr std::array<double, kDof> kGearTable4 = {62.61, 107.36, 53.69, 76.01, 71.91, 76.73};
constexpr std::array<double, kDof> kTauMaxTable4 = {97.6, 180.4, 30, 24.2, 20.1, 21.3};

// A table row's geometry and link inertia: DH a, alpha, d (m, rad), mass (kg), COM (m) and
// principal inertias (kg·m²).
template <typename Row>
void SetLink(const Row& r, LinkDescription& l) {
  l.a = r.a;
  l.alpha = r.alpha;
  l.d = r.d;
  l.m = r.m;
  l.r = Vector3(r.rx, r.ry, r.rz);
  l.I = Vector3(r.Ixx, r.Iyy, r.Izz);
}

// Joint j's limits: Table 4's torque (N·m) and the joint range given in degrees.
void SetLimits(int j, double q_min_deg, double q_max_deg, LinkDescription& l) {
  l.tau_max = kTauMaxTable4[j];
  l.q_min = q_min_deg * kDeg;
  l.q_max = q_max_deg * kDeg;
}

}  // namespace

ModelDescription Puma560Akb() {
  ModelDescription d;
  d.name = std::string(kPuma560Akb);
  d.convention = DhConvention::kModified;
  d.base_height = 0.6718;
  d.w_s = 0.02;
  // a[j-1], alpha[j-1], d[j] (Table 3 with d2 = 0.2435); mass (Table 1); COM (Table 2 with
  // link-2 rz = −0.016); principal inertias (AKB).
  struct Row {
    double a, alpha, d, m, rx, ry, rz, Ixx, Iyy, Izz;
  };
  constexpr std::array<Row, kDof> rows = {{
      {0, 0, 0, 0, 0, 0, 0, 0, 0, 0.35},
      {0, -kPi / 2, 0.2435, 17.4, 0.068, 0.006, -0.016, 0.130, 0.524, 0.539},
      {0.4318, 0, -0.0934, 4.8, 0, -0.070, 0.014, 0.066, 0.0125, 0.066},
      {-0.0203, kPi / 2, 0.4331, 0.82, 0, 0, -0.019, 1.8e-3, 1.8e-3, 1.3e-3},
      {0, -kPi / 2, 0, 0.34, 0, 0, 0, 0.30e-3, 0.30e-3, 0.40e-3},
      {0, kPi / 2, 0, 0.09, 0, 0, 0.032, 0.15e-3, 0.15e-3, 0.04e-3},
  }};
  constexpr std::array<double, kDof> Jm = {291e-6, 409e-6, 299e-6, 35e-6, 35e-6, 35e-6};
  constexpr std::array<double, kDof> b = {5.80, 9.50, 3.98, 0.41, 0.43, 0.22};
  constexpr std::array<double, kDof> tau_c = {6.3, 5.5, 2.6, 1.3, 1.0, 1.2};
  // The usual PUMA ranges with joints 2 and 3 negated: AKB's joints 2 and 3 turn the other way.
  constexpr std::array<double, kDof> q_min = {-160, -225, -45, -110, -100, -266};
  constexpr std::array<double, kDof> q_max = {160, 45, 225, 170, 100, 266};
  for (int j = 0; j < kDof; ++j) {
    LinkDescription& l = d.links[j];
    SetLink(rows[j], l);
    l.Jm = Jm[j];
    l.G = kGearTable4[j];
    l.b = b[j];
    l.tau_c_pos = tau_c[j];
    l.tau_c_neg = -tau_c[j];
    SetLimits(j, q_min[j], q_max[j], l);
  }
  return d;
}

ModelDescription Puma560Rtb() {
  ModelDescription d;
  d.name = std::string(kPuma560Rtb);
  d.convention = DhConvention::kStandard;
  d.base_height = 0;
  d.w_s = 0;  // RTB: Coulomb friction switches sign with qd, no smoothing
  // d, a, alpha, m, COM r in frame j, Ixx Iyy Izz, Jm, G, B (motor side), Tc+, Tc− (motor side).
  struct Row {
    double d, a, alpha, m, rx, ry, rz, Ixx, Iyy, Izz, Jm, G, B, Tc_pos, Tc_neg;
  };
  constexpr std::array<Row, kDof> rows = {{
      {0, 0, kPi / 2, 0, 0, 0, 0, 0, 0.35, 0, 200e-6, -62.6111, 1.48e-3, 0.395, -0.435},
      {0, 0.4318, 0, 17.4, -0.3638, 0.006, 0.2275, 0.13, 0.524, 0.539, 200e-6, 107.815, 0.817e-3,
       0.126, -0.071},
      {0.15005, 0.0203, -kPi / 2, 4.8, -0.0203, -0.0141, 0.070, 0.066, 0.086, 0.0125, 200e-6,
       -53.7063, 1.38e-3, 0.132, -0.105},
      {0.4318, 0, kPi / 2, 0.82, 0, 0.019, 0, 1.8e-3, 1.3e-3, 1.8e-3, 33e-6, 76.0364, 71.2e-6,
       11.2e-3, -16.9e-3},
      {0, 0, -kPi / 2, 0.34, 0, 0, 0, 0.3e-3, 0.4e-3, 0.3e-3, 33e-6, 71.923, 82.6e-6, 9.26e-3,
       -14.5e-3},
      {0, 0, 0, 0.09, 0, 0, 0.032, 0.15e-3, 0.15e-3, 0.04e-3, 33e-6, 76.686, 36.7e-6, 3.96e-3,
       -10.5e-3},
  }};
  constexpr std::array<double, kDof> q_min = {-160, -45, -225, -110, -100, -266};
  constexpr std::array<double, kDof> q_max = {160, 225, 45, 170, 100, 266};
  for (int j = 0; j < kDof; ++j) {
    LinkDescription& l = d.links[j];
    SetLink(rows[j], l);
    const Row& r = rows[j];
    l.Jm = r.Jm;
    l.G = r.G;
    // RTB's link-side conventions: viscous G²·B, Coulomb |G|·Tc±.
    l.b = r.G * r.G * r.B;
    l.tau_c_pos = std::abs(r.G) * r.Tc_pos;
    l.tau_c_neg = std::abs(r.G) * r.Tc_neg;
    SetLimits(j, q_min[j], q_max[j], l);
  }
  return d;
}

absl::StatusOr<Model> MakeModel(absl::string_view name, const Features& features) {
  // Each table with its closed-form dynamics, generated from the same numbers (closed_form/).
  if (name == kPuma560Akb) {
    return BuildModel(Puma560Akb(), features, &Puma560AkbRigidBody);
  }
  if (name == kPuma560Rtb) {
    return BuildModel(Puma560Rtb(), features, &Puma560RtbRigidBody);
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "model: unknown model '", name, "'; expected one of ", absl::StrJoin(ModelNames(), ", ")));
}

std::vector<absl::string_view> ModelNames() { return {kPuma560Akb, kPuma560Rtb}; }

Vector6 Qz() { return Vector6::Zero(); }
Vector6 Qr() { return (Vector6() << 0, kPi / 2, -kPi / 2, 0, 0, 0).finished(); }
Vector6 Qs() { return (Vector6() << 0, 0, -kPi / 2, 0, 0, 0).finished(); }
Vector6 Qn() { return (Vector6() << 0, kPi / 4, kPi, 0, kPi / 4, 0).finished(); }

}  // namespace pumatune::robot

// A six-revolute-joint serial chain described as data (DH convention, per-link inertia, drive
// train), and the immutable compiled Model that the kinematics and dynamics algorithms read.
// SI units: m, kg, s, rad, N·m.
#pragma once

#include <array>
#include <string>

#include "worker/robot/types.h"

namespace pumatune::robot {

enum class DhConvention {
  // A(i) = RotZ(q[i]) · TransZ(d[i]) · TransX(a[i]) · RotX(alpha[i])  (Denavit–Hartenberg 1955).
  kStandard,
  // T(i-1,i) = RotX(alpha[i-1]) · TransX(a[i-1]) · RotZ(q[i]) · TransZ(d[i])  (Craig 1986).
  kModified,
};

// One link and the drive of the joint that moves it, as a parameter table lists them.
struct LinkDescription {
  // DH parameters of this row: a (m), alpha (rad), d (m). For kModified, a and alpha are
  // a[i-1] and alpha[i-1] of the row's joint i.
  double a = 0, alpha = 0, d = 0;
  double m = 0;                 // mass, kg
  Vector3 r = Vector3::Zero();  // centre of mass in the link's DH frame, m
  Vector3 I = Vector3::Zero();  // principal inertia Ixx, Iyy, Izz about the COM, kg·m²
  double Jm = 0;                // rotor inertia, motor side, kg·m²
  double G = 1;                 // gear ratio (sign gives the motor's sense)
  double b = 0;                 // viscous friction, link side, N·m·s/rad
  double tau_c_pos = 0;         // Coulomb friction for qd > 0, link side, N·m (>= 0)
  double tau_c_neg = 0;         // Coulomb friction for qd < 0, link side, N·m (<= 0)
  double tau_max = 0;           // actuator torque limit, link side, N·m
  double q_min = 0, q_max = 0;  // joint limits, rad
};

struct ModelDescription {
  std::string name;
  DhConvention convention = DhConvention::kModified;
  double base_height = 0;  // the world frame sits base_height below frame 0, m
  std::array<LinkDescription, kDof> links;
  // Coulomb smoothing: tau_c · tanh(qd / w_s), rad/s; 0 gives the ideal discontinuous Coulomb law.
  double w_s = 0;
  double g = 9.81;  // gravity along −z of the world, m/s²
};

// Effects that can be switched off, e.g. for identities that hold only without them.
struct Features {
  bool friction = true;
  bool armature = true;
};

// M(q) without armature (both triangles) and the bias C(q, qd) qd + g(q) without friction or
// wrench, in closed form for one parameter table (closed_form/).
using RigidBodyTerms = void (*)(const Vector6& q, const Vector6& qd, Matrix6& M, Vector6& bias);

// The compiled chain. Every joint turns about the z axis of its body frame, through the body
// frame's origin; X_tree places that frame in the parent body frame at q = 0.
struct Model {
  std::string name;
  Transform base;                      // frame 0 in the world
  std::array<Transform, kDof> X_tree;  // body i's joint frame in body i-1's frame
  Transform tool;                      // the flange in body 6's frame
  Vector3 gravity;                     // in the world frame, m/s²

  // Inertia of body i about its own origin, in its own frame.
  Vector6 mass;                   // m, kg
  std::array<Vector3, kDof> h;    // first moment m·c, kg·m
  std::array<Matrix3, kDof> I_O;  // rotational inertia about the origin, kg·m²

  // Drive train, link side.
  Vector6 Im;                    // armature Jm·G², added to the diagonal of M, kg·m²
  Vector6 b;                     // viscous friction, N·m·s/rad
  Vector6 tau_c_pos, tau_c_neg;  // Coulomb friction, N·m
  double w_s = 0;                // Coulomb smoothing, rad/s
  Vector6 tau_max;               // actuator limit, N·m
  Vector6 q_min, q_max;          // joint limits, rad
  Features features;
  // Set by MakeModel for a known table; ForwardDynamics then uses it instead of RNEA and CRBA.
  // Whoever changes the geometry or inertias above must reset it to nullptr, or, when every
  // body's mass, h and I_O are multiplied by the same s, multiply rigid_body_scale by s.
  RigidBodyTerms closed_form = nullptr;
  // The closed form's M (without armature) and bias C qd + g are multiplied by it: both are linear
  // in the inertial parameters (mass, h, I_O), so scaling all of them by s scales both by s. The
  // armature and friction are not scaled. Read only with closed_form set.
  double rigid_body_scale = 1;
};

// Compiles a parameter table into a Model, zeroing the effects that `features` switches off.
Model BuildModel(const ModelDescription& description, const Features& features = {});

}  // namespace pumatune::robot

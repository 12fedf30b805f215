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

struct PlantVariant;  // variant.h

// The compiled chain. Every joint turns about the z axis of its body frame, through the body
// frame's origin; X_tree places that frame in the parent body frame at q = 0.
//
// Immutable once built: only BuildModel (and through it MakeModel) and ApplyVariant (variant.h)
// write its state, so a closed form, when the model has one, always matches its inertias (times
// rigid_body_scale). Copies and assignment carry a whole built model; a default-constructed Model
// is only a placeholder to assign a built one to. For the generic chain on the same model,
// WithGenericDynamics.
class Model {
 public:
  Model() = default;

  const std::string& name() const { return name_; }
  const Transform& base() const { return base_; }  // frame 0 in the world
  // Body i's joint frame in body i-1's frame.
  const std::array<Transform, kDof>& X_tree() const { return X_tree_; }
  const Transform& tool() const { return tool_; }      // the flange in body 6's frame
  const Vector3& gravity() const { return gravity_; }  // world frame, m/s²

  // Inertia of body i about its own origin, in its own frame.
  const Vector6& mass() const { return mass_; }                  // m, kg
  const std::array<Vector3, kDof>& h() const { return h_; }      // first moment m·c, kg·m
  const std::array<Matrix3, kDof>& I_O() const { return I_O_; }  // rotational, kg·m²

  // Drive train, link side.
  const Vector6& Im() const { return Im_; }  // armature Jm·G², added to the diagonal of M, kg·m²
  const Vector6& b() const { return b_; }    // viscous friction, N·m·s/rad
  const Vector6& tau_c_pos() const { return tau_c_pos_; }  // Coulomb friction, qd > 0, N·m
  const Vector6& tau_c_neg() const { return tau_c_neg_; }  // Coulomb friction, qd < 0, N·m
  double w_s() const { return w_s_; }                      // Coulomb smoothing, rad/s
  const Vector6& tau_max() const { return tau_max_; }      // actuator limit, N·m
  const Vector6& q_min() const { return q_min_; }          // joint limits, rad
  const Vector6& q_max() const { return q_max_; }
  const Features& features() const { return features_; }

  // M (without armature) and C qd + g in closed form for the inertias above, or nullptr:
  // ForwardDynamics then uses it, times rigid_body_scale(), instead of RNEA and CRBA.
  RigidBodyTerms closed_form() const { return closed_form_; }
  // The closed form's M (without armature) and bias C qd + g are multiplied by it: both are linear
  // in the inertial parameters (mass, h, I_O), so scaling all of them by s scales both by s. The
  // armature and friction are not scaled. 1 without a closed form.
  double rigid_body_scale() const { return rigid_body_scale_; }

  // The same model with the closed form dropped: ForwardDynamics runs the generic RNEA and CRBA
  // on the same inertias (for cross-checks and benchmarks of the closed form).
  Model WithGenericDynamics() const;

 private:
  friend Model BuildModel(const ModelDescription& description, const Features& features,
                          RigidBodyTerms closed_form);
  friend Model ApplyVariant(const Model& nominal, const PlantVariant& v);

  std::string name_;
  Transform base_;
  std::array<Transform, kDof> X_tree_;
  Transform tool_;
  Vector3 gravity_;
  Vector6 mass_;
  std::array<Vector3, kDof> h_;
  std::array<Matrix3, kDof> I_O_;
  Vector6 Im_;
  Vector6 b_;
  Vector6 tau_c_pos_, tau_c_neg_;
  double w_s_ = 0;
  Vector6 tau_max_;
  Vector6 q_min_, q_max_;
  Features features_;
  RigidBodyTerms closed_form_ = nullptr;
  double rigid_body_scale_ = 1;
};

// Compiles a parameter table into a Model, zeroing the effects that `features` switches off.
// `closed_form`, when given, must compute M (without armature) and C qd + g of exactly this table
// (closed_form/ has MakeModel's two); without it ForwardDynamics runs the generic RNEA and CRBA.
Model BuildModel(const ModelDescription& description, const Features& features = {},
                 RigidBodyTerms closed_form = nullptr);

}  // namespace pumatune::robot

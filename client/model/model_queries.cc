#include "client/model/model_queries.h"

#include <memory>

#include "worker/robot/dynamics.h"
#include "worker/robot/kinematics.h"

namespace pumatune::cli {
namespace {

Quantity JointVector(const std::string& key, const std::string& title, const robot::Vector6& v) {
  return {key, title, v, JointLabels(), {}};
}

Quantity JointMatrix(const std::string& key, const std::string& title, const robot::Matrix6& M) {
  return {key, title, M, JointLabels(), JointLabels()};
}

}  // namespace

const std::vector<ModelQuerySpec>& ModelQuerySpecs() {
  static const std::vector<ModelQuerySpec> specs = {
      {ModelQuery::kFk, "fk",
       "Forward kinematics: the flange position (m) and rotation in the world", false, false, false,
       false, false},
      {ModelQuery::kJacobian, "jacobian",
       "Geometric Jacobian J(q) of the flange in the world (rows vx, vy, vz, wx, wy, wz)", false,
       false, false, false, false},
      {ModelQuery::kRne, "rne",
       "Inverse dynamics by recursive Newton-Euler: tau = M qdd + C qd + g + tau_f (N·m)", true,
       true, false, true, true},
      {ModelQuery::kMass, "mass", "Joint-space inertia matrix M(q), armature included (kg·m²)",
       false, false, false, false, true},
      {ModelQuery::kGravity, "gravity", "Gravity torque g(q) (N·m)", false, false, false, false,
       false},
      {ModelQuery::kAccel, "accel",
       "Forward dynamics: qdd = M^-1 (tau - C qd - g - tau_f) (rad/s²)", true, false, true, true,
       true},
  };
  return specs;
}

std::vector<Quantity> EvaluateModelQuery(const robot::Model& model, ModelQuery query,
                                         const ModelInputs& in) {
  const auto data = std::make_unique<robot::Data>();
  switch (query) {
    case ModelQuery::kFk: {
      const robot::Transform pose = robot::FlangePose(model, in.q);
      return {{"position", "flange position p in the world, m", pose.p, {"x", "y", "z"}, {}},
              {"rotation",
               "flange rotation R in the world (columns: flange axes)",
               pose.R,
               {"x", "y", "z"},
               {"x", "y", "z"}}};
    }
    case ModelQuery::kJacobian:
      return {{"J",
               "geometric Jacobian J(q): [v (m/s); ω (rad/s)] = J qd",
               robot::FlangeJacobian(model, in.q),
               JointLabels(),
               {"vx", "vy", "vz", "ωx", "ωy", "ωz"}}};
    case ModelQuery::kRne:
      return {JointVector("tau", "joint torque tau = M qdd + C qd + g + tau_f, N·m",
                          robot::Rnea(model, *data, in.q, in.qd, in.qdd))};
    case ModelQuery::kMass:
      return {JointMatrix("M", "joint-space inertia M(q), kg·m²", robot::Crba(model, *data, in.q))};
    case ModelQuery::kGravity:
      return {JointVector("g", "gravity torque g(q), N·m", robot::Gravity(model, *data, in.q))};
    case ModelQuery::kAccel:
      return {JointVector("qdd", "joint acceleration qdd = M⁻¹ (tau − C qd − g − tau_f), rad/s²",
                          robot::ForwardDynamics(model, *data, in.q, in.qd, in.tau))};
  }
  return {};
}

}  // namespace pumatune::cli

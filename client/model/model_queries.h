// The robot-model queries of `pumatune model` (SPEC 1.3), each computing named quantities:
//   fk        flange pose in the world: position p (m) and rotation R
//   jacobian  geometric Jacobian J(q) (6×6; rows vx, vy, vz, ωx, ωy, ωz)
//   rne       inverse dynamics tau = M(q) qdd + C(q, qd) qd + g(q) + tau_f(qd) (N·m)
//   mass      joint-space inertia M(q) with armature (kg·m²)
//   gravity   gravity torque g(q) (N·m)
//   accel     forward dynamics qdd = M⁻¹ (tau − C qd − g − tau_f) (rad/s²)
#pragma once

#include <string>
#include <vector>

#include "client/model/quantity.h"
#include "worker/robot/model.h"

namespace pumatune::cli {

enum class ModelQuery { kFk, kJacobian, kRne, kMass, kGravity, kAccel };

// What a query reads besides q, for its command-line options.
struct ModelQuerySpec {
  ModelQuery query;
  const char* name;         // subcommand name
  const char* description;  // for --help
  bool reads_qd, reads_qdd, reads_tau;
  bool uses_friction, uses_armature;
};

// Every query, in the order of the header comment.
const std::vector<ModelQuerySpec>& ModelQuerySpecs();

// The joint state a query reads: rad, rad/s, rad/s², N·m.
struct ModelInputs {
  robot::Vector6 q = robot::Vector6::Zero();
  robot::Vector6 qd = robot::Vector6::Zero();
  robot::Vector6 qdd = robot::Vector6::Zero();
  robot::Vector6 tau = robot::Vector6::Zero();
};

std::vector<Quantity> EvaluateModelQuery(const robot::Model& model, ModelQuery query,
                                         const ModelInputs& inputs);

}  // namespace pumatune::cli

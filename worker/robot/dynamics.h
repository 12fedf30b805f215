// Rigid-body dynamics of the chain, in the form
//   tau = M(q) qdd + C(q, qd) qd + g(q) + tau_f(qd) − J(q)ᵀ F_ext            (SPEC 1.3)
// where M includes the armature Im on its diagonal and F_ext is the wrench the environment applies
// on the flange. This is the paper's eq. 1: M = A, and B[qd qd] + C[qd²] = C(q, qd) qd.
// All vectors are 6 joints; SI units: rad, rad/s, rad/s², N·m, N.
// Every function writes only into `data` and allocates nothing.
#pragma once

#include "worker/robot/data.h"
#include "worker/robot/model.h"

namespace pumatune::robot {

// Joint friction opposing motion: tau_f = b qd + tau_c(qd), with tau_c = tau_c± · tanh(qd / w_s)
// (tau_c+ for qd ≥ 0, |tau_c−| for qd < 0), or the ideal tau_c± · sign(qd) when w_s = 0.
Vector6 Friction(const Model& model, const Vector6& qd);

// Recursive Newton–Euler inverse dynamics (Luh, Walker & Paul 1980): the full left-hand side
// above, friction and armature included. Result in data.tau.
const Vector6& Rnea(const Model& model, Data& data, const Vector6& q, const Vector6& qd,
                    const Vector6& qdd, const Wrench& f_ext = {});

// g(q), the gravity torque; equivalent to Rnea(q, 0, 0).
Vector6 Gravity(const Model& model, Data& data, const Vector6& q);

// C(q, qd) qd, the Coriolis and centrifugal torque; Rnea(q, qd, 0) − g(q) − tau_f(qd).
Vector6 Coriolis(const Model& model, Data& data, const Vector6& q, const Vector6& qd);

// M(q), the joint-space inertia matrix with armature, by the composite rigid body algorithm
// (Walker & Orin 1982). Result in data.M (both triangles).
const Matrix6& Crba(const Model& model, Data& data, const Vector6& q);

// M(q) built column by column as Rnea(q, 0, e_j) − Rnea(q, 0, 0) with gravity and friction
// cancelling: the naive method, kept for cross-checks and the benchmark.
Matrix6 MassMatrixByRnea(const Model& model, Data& data, const Vector6& q);

// Forward dynamics qdd = M⁻¹ (tau − C qd − g − tau_f + Jᵀ F_ext), with M from Crba and a
// L D Lᵀ solve, or M and C qd + g from model.closed_form() (times model.rigid_body_scale()) when
// the model has one (model.h; Model::WithGenericDynamics drops it).
// Result in data.qdd; NaN if M is not positive definite.
const Vector6& ForwardDynamics(const Model& model, Data& data, const Vector6& q, const Vector6& qd,
                               const Vector6& tau, const Wrench& f_ext = {});

// Kinetic energy ½ qdᵀ M(q) qd (armature included), J.
double KineticEnergy(const Model& model, Data& data, const Vector6& q, const Vector6& qd);

// Potential energy U(q) = −Σ m_i gravityᵀ c_i of the link centres of mass in the world, J;
// g(q) = ∂U/∂q.
double PotentialEnergy(const Model& model, Data& data, const Vector6& q);

}  // namespace pumatune::robot

// Per-simulation workspace for the kinematics and dynamics algorithms (Pinocchio's Data): every
// intermediate lives here, at fixed size, so that the algorithms never allocate.
#pragma once

#include <array>

#include "worker/robot/types.h"

namespace pumatune::robot {

struct Data {
  // Joint placement: body i in body i-1 (R_i = X_tree.R · RotZ(q_i), p_i = X_tree.p).
  std::array<Transform, kDof> X;
  // Body poses in the world frame, and the flange's.
  std::array<Transform, kDof> oMi;
  Transform oMf;

  // Recursive Newton–Euler, in body coordinates.
  std::array<Vector3, kDof> w, wd, a;  // angular velocity, angular and linear origin acceleration
  std::array<Vector3, kDof> f, n;      // wrench transmitted from body i-1 to body i
  Vector6 tau;

  // Composite rigid bodies (CRBA): mass, first moment and inertia about the body origin.
  Vector6 mc;
  std::array<Vector3, kDof> hc;
  std::array<Matrix3, kDof> Ic;
  Matrix6 M;

  Matrix6 LD;  // M = L D Lᵀ: L strictly below the diagonal, D⁻¹ on it (cholesky.h)
  Vector6 qdd;
};

}  // namespace pumatune::robot

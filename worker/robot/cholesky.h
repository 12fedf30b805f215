// Square-root-free Cholesky factorisation M = L D Lᵀ of a 6×6 symmetric positive definite matrix
// (L unit lower triangular, D diagonal) and the solve M x = b, unrolled at fixed size (Golub &
// Van Loan, Algorithm 4.1.2). Six divisions and no square roots: faster than L Lᵀ with its six
// square roots and 27 divisions, and than Eigen::LLT, which dispatches to its blocked routine.
#pragma once

#include "worker/robot/types.h"

namespace pumatune::robot {

// Factorises M into LD: L strictly below the diagonal, D⁻¹ on it. False if M is not positive
// definite (some d_j ≤ 0).
inline bool LdltFactor(const Matrix6& M, Matrix6& LD) {
  double d[kDof];
  for (int j = 0; j < kDof; ++j) {
    // v_k = L(j,k) d_k; d_j = M(j,j) − Σ_k L(j,k) v_k.
    double v[kDof];
    d[j] = M(j, j);
    for (int k = 0; k < j; ++k) {
      v[k] = LD(j, k) * d[k];
      d[j] -= LD(j, k) * v[k];
    }
    if (!(d[j] > 0)) return false;
    const double d_inv = 1.0 / d[j];
    LD(j, j) = d_inv;
    // L(i,j) = (M(i,j) − Σ_k L(i,k) v_k) / d_j.
    for (int i = j + 1; i < kDof; ++i) {
      double s = M(i, j);
      for (int k = 0; k < j; ++k) s -= LD(i, k) * v[k];
      LD(i, j) = s * d_inv;
    }
  }
  return true;
}

// x = (L D Lᵀ)⁻¹ b: forward substitution with L, scaling by D⁻¹, back substitution with Lᵀ.
inline Vector6 LdltSolve(const Matrix6& LD, const Vector6& b) {
  Vector6 y;
  for (int i = 0; i < kDof; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= LD(i, k) * y[k];
    y[i] = s;
  }
  Vector6 x;
  for (int i = kDof - 1; i >= 0; --i) {
    double s = y[i] * LD(i, i);
    for (int k = i + 1; k < kDof; ++k) s -= LD(k, i) * x[k];
    x[i] = s;
  }
  return x;
}

}  // namespace pumatune::robot

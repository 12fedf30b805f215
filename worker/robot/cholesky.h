// In-place Cholesky factorisation M = L Lᵀ of a 6×6 symmetric positive definite matrix and the
// solve M x = b, unrolled at fixed size (Golub & Van Loan, Algorithm 4.2.1). Faster than
// Eigen::LLT at this size, which dispatches to its blocked routine.
#pragma once

#include <cmath>
#include <limits>

#include "worker/robot/types.h"

namespace pumatune::robot {

// Factorises M into the lower triangle of L; false if M is not positive definite.
inline bool CholeskyFactor(const Matrix6& M, Matrix6& L) {
  for (int j = 0; j < kDof; ++j) {
    double d = M(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0)) return false;
    const double Ljj = std::sqrt(d);
    L(j, j) = Ljj;
    for (int i = j + 1; i < kDof; ++i) {
      double s = M(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / Ljj;
    }
  }
  return true;
}

// x = (L Lᵀ)⁻¹ b by forward and back substitution.
inline Vector6 CholeskySolve(const Matrix6& L, const Vector6& b) {
  Vector6 y;
  for (int i = 0; i < kDof; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= L(i, k) * y[k];
    y[i] = s / L(i, i);
  }
  Vector6 x;
  for (int i = kDof - 1; i >= 0; --i) {
    double s = y[i];
    for (int k = i + 1; k < kDof; ++k) s -= L(k, i) * x[k];
    x[i] = s / L(i, i);
  }
  return x;
}

}  // namespace pumatune::robot

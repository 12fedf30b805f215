#include "worker/robot/kinematics.h"

#include <cmath>

namespace pumatune::robot {

void ComputeJointPlacements(const Model& model, Data& data, const Vector6& q) {
  for (int i = 0; i < kDof; ++i) {
    const Matrix3& T = model.X_tree()[i].R;
    const double c = std::cos(q[i]), s = std::sin(q[i]);
    // R = T · RotZ(q), column by column.
    Matrix3& R = data.X[i].R;
    R.col(0) = c * T.col(0) + s * T.col(1);
    R.col(1) = c * T.col(1) - s * T.col(0);
    R.col(2) = T.col(2);
    data.X[i].p = model.X_tree()[i].p;
  }
}

void ForwardKinematics(const Model& model, Data& data, const Vector6& q) {
  ComputeJointPlacements(model, data, q);
  Transform parent = model.base();
  for (int i = 0; i < kDof; ++i) {
    data.oMi[i] = parent * data.X[i];
    parent = data.oMi[i];
  }
  data.oMf = data.oMi[kDof - 1] * model.tool();
}

Transform FlangePose(const Model& model, const Vector6& q) {
  Data data;
  ForwardKinematics(model, data, q);
  return data.oMf;
}

Jacobian FlangeJacobian(const Model& model, const Vector6& q) {
  Data data;
  ForwardKinematics(model, data, q);
  Jacobian J;
  for (int i = 0; i < kDof; ++i) {
    const Vector3 z = data.oMi[i].R.col(2);
    J.block<3, 1>(0, i) = z.cross(data.oMf.p - data.oMi[i].p);
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

}  // namespace pumatune::robot

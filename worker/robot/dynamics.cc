#include "worker/robot/dynamics.h"

#include <cmath>
#include <limits>

#include "worker/robot/cholesky.h"
#include "worker/robot/kinematics.h"

namespace pumatune::robot {
namespace {

// z × v and (s z), written out: every joint turns about its body frame's z axis.
inline Vector3 ZCross(const Vector3& v) { return Vector3(-v.y(), v.x(), 0); }
inline Vector3 AlongZ(double s) { return Vector3(0, 0, s); }

// The Newton–Euler recursion over the placements already in data.X. With `with_gravity` the base
// accelerates upward at −gravity, which adds g(q) (Luh, Walker & Paul's trick). Writes the joint
// torques n_i · z_i into data.tau, without friction or armature.
void NewtonEuler(const Model& model, Data& data, const Vector6& qd, const Vector6& qdd,
                 bool with_gravity, const Wrench& f_ext) {
  // Forward pass: body velocities and accelerations, and the wrench each body needs.
  Vector3 w_parent = Vector3::Zero(), wd_parent = Vector3::Zero();
  Vector3 a_parent =
      with_gravity ? Vector3(-(model.base().R.transpose() * model.gravity())) : Vector3::Zero();
  for (int i = 0; i < kDof; ++i) {
    const Matrix3& R = data.X[i].R;
    const Vector3& p = data.X[i].p;
    const Vector3 w_in = R.transpose() * w_parent;
    Vector3& w = data.w[i];
    Vector3& wd = data.wd[i];
    Vector3& a = data.a[i];
    w = w_in + AlongZ(qd[i]);
    wd = R.transpose() * wd_parent - qd[i] * ZCross(w_in) + AlongZ(qdd[i]);
    a = R.transpose() * (a_parent + wd_parent.cross(p) + w_parent.cross(w_parent.cross(p)));
    // Newton–Euler about the body origin, with h = m c and I_O the inertia about the origin.
    const Vector3& h = model.h()[i];
    const Matrix3& I = model.I_O()[i];
    data.f[i] = model.mass()[i] * a + wd.cross(h) + w.cross(w.cross(h));
    data.n[i] = I * wd + w.cross(I * w) + h.cross(a);
    w_parent = w;
    wd_parent = wd;
    a_parent = a;
  }

  // Backward pass. Beyond the flange, body 6 pushes on the environment with −F_ext.
  Vector3 f_child = Vector3::Zero(), n_child = Vector3::Zero();
  if (!f_ext.force.isZero() || !f_ext.moment.isZero()) {
    Matrix3 oR6 = model.base().R;
    for (int i = 0; i < kDof; ++i) oR6 = oR6 * data.X[i].R;
    const Vector3 force_6 = oR6.transpose() * f_ext.force;
    f_child = -force_6;
    n_child = -(oR6.transpose() * f_ext.moment + model.tool().p.cross(force_6));
  }
  for (int i = kDof - 1; i >= 0; --i) {
    data.f[i] += f_child;
    data.n[i] += n_child;
    data.tau[i] = data.n[i].z();
    if (i > 0) {
      // Express body i's wrench in body i-1, about its origin.
      const Matrix3& R = data.X[i].R;
      f_child = R * data.f[i];
      n_child = R * data.n[i] + data.X[i].p.cross(f_child);
    }
  }
}

// The composite rigid body algorithm over the placements already in data.X.
void CompositeRigidBody(const Model& model, Data& data) {
  for (int i = 0; i < kDof; ++i) {
    data.mc[i] = model.mass()[i];
    data.hc[i] = model.h()[i];
    data.Ic[i] = model.I_O()[i];
  }
  for (int j = kDof - 1; j >= 0; --j) {
    // Force about body j's origin that a unit qdd_j needs: n = I_c z, f = z × h_c.
    Vector3 n = data.Ic[j].col(2);
    Vector3 f = ZCross(data.hc[j]);
    data.M(j, j) = n.z() + model.Im()[j];
    for (int i = j; i > 0; --i) {
      const Matrix3& R = data.X[i].R;
      const Vector3& p = data.X[i].p;
      f = R * f;
      n = R * n + p.cross(f);
      data.M(i - 1, j) = data.M(j, i - 1) = n.z();
    }
    if (j > 0) {
      // Add the composite body j to its parent: with Rh = R h_c,
      // I_parent += R I_c Rᵀ − [Rh]×[p]× − [p]×[Rh]× − m [p]×[p]×. With [a]×[b]× = b aᵀ − (a·b) 1
      // and u = Rh + m p / 2 the last three terms are 2 (p·u) 1 − (p uᵀ + u pᵀ). The sum is
      // symmetric: its upper triangle is computed and mirrored.
      const Matrix3& R = data.X[j].R;
      const Vector3& p = data.X[j].p;
      const Vector3 Rh = R * data.hc[j];
      const double m = data.mc[j];
      const Vector3 u = Rh + 0.5 * m * p;
      const double pu2 = 2 * p.dot(u);
      const Matrix3 RI = R * data.Ic[j];
      Matrix3 I;
      for (int r = 0; r < 3; ++r) {
        for (int c = r; c < 3; ++c) {
          I(r, c) = I(c, r) =
              RI.row(r).dot(R.row(c)) - p[r] * u[c] - u[r] * p[c] + (r == c ? pu2 : 0);
        }
      }
      data.Ic[j - 1] += I;
      data.hc[j - 1] += Rh + m * p;
      data.mc[j - 1] += m;
    }
  }
}

}  // namespace

Vector6 Friction(const Model& model, const Vector6& qd) {
  Vector6 tau_f;
  for (int i = 0; i < kDof; ++i) {
    const double s = model.w_s() > 0 ? std::tanh(qd[i] / model.w_s())
                                     : static_cast<double>((qd[i] > 0) - (qd[i] < 0));
    const double tau_c = s >= 0 ? model.tau_c_pos()[i] : -model.tau_c_neg()[i];
    tau_f[i] = model.b()[i] * qd[i] + tau_c * s;
  }
  return tau_f;
}

const Vector6& Rnea(const Model& model, Data& data, const Vector6& q, const Vector6& qd,
                    const Vector6& qdd, const Wrench& f_ext) {
  ComputeJointPlacements(model, data, q);
  NewtonEuler(model, data, qd, qdd, /*with_gravity=*/true, f_ext);
  data.tau += model.Im().cwiseProduct(qdd) + Friction(model, qd);
  return data.tau;
}

Vector6 Gravity(const Model& model, Data& data, const Vector6& q) {
  ComputeJointPlacements(model, data, q);
  NewtonEuler(model, data, Vector6::Zero(), Vector6::Zero(), /*with_gravity=*/true, {});
  return data.tau;
}

Vector6 Coriolis(const Model& model, Data& data, const Vector6& q, const Vector6& qd) {
  ComputeJointPlacements(model, data, q);
  NewtonEuler(model, data, qd, Vector6::Zero(), /*with_gravity=*/false, {});
  return data.tau;
}

const Matrix6& Crba(const Model& model, Data& data, const Vector6& q) {
  ComputeJointPlacements(model, data, q);
  CompositeRigidBody(model, data);
  return data.M;
}

Matrix6 MassMatrixByRnea(const Model& model, Data& data, const Vector6& q) {
  ComputeJointPlacements(model, data, q);
  Matrix6 M;
  for (int j = 0; j < kDof; ++j) {
    NewtonEuler(model, data, Vector6::Zero(), Vector6::Unit(j), /*with_gravity=*/false, {});
    M.col(j) = data.tau;
    M(j, j) += model.Im()[j];
  }
  return M;
}

const Vector6& ForwardDynamics(const Model& model, Data& data, const Vector6& q, const Vector6& qd,
                               const Vector6& tau, const Wrench& f_ext) {
  Vector6 rhs;
  if (model.closed_form() != nullptr) {
    // M and C qd + g in closed form, times rigid_body_scale (linear in the inertias); the
    // armature on M's diagonal and + Jᵀ F_ext (SPEC 1.3).
    model.closed_form()(q, qd, data.M, data.tau);
    if (model.rigid_body_scale() != 1) {
      data.M *= model.rigid_body_scale();
      data.tau *= model.rigid_body_scale();
    }
    data.M.diagonal() += model.Im();
    rhs = tau - data.tau - Friction(model, qd);
    if (!f_ext.force.isZero() || !f_ext.moment.isZero()) {
      Eigen::Matrix<double, 6, 1> F;
      F << f_ext.force, f_ext.moment;
      rhs.noalias() += FlangeJacobian(model, q).transpose() * F;
    }
  } else {
    ComputeJointPlacements(model, data, q);
    // Bias torque C qd + g − Jᵀ F_ext from one Newton–Euler pass with qdd = 0.
    NewtonEuler(model, data, qd, Vector6::Zero(), /*with_gravity=*/true, f_ext);
    rhs = tau - data.tau - Friction(model, qd);
    CompositeRigidBody(model, data);
  }
  if (LdltFactor(data.M, data.LD)) {
    data.qdd = LdltSolve(data.LD, rhs);
  } else {
    data.qdd.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return data.qdd;
}

double KineticEnergy(const Model& model, Data& data, const Vector6& q, const Vector6& qd) {
  return 0.5 * qd.dot(Crba(model, data, q) * qd);
}

double PotentialEnergy(const Model& model, Data& data, const Vector6& q) {
  ForwardKinematics(model, data, q);
  double U = 0;
  for (int i = 0; i < kDof; ++i) {
    // World first moment m c_world = R h + m p.
    const Vector3 mc = data.oMi[i].R * model.h()[i] + model.mass()[i] * data.oMi[i].p;
    U -= model.gravity().dot(mc);
  }
  return U;
}

}  // namespace pumatune::robot

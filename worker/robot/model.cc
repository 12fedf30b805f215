#include "worker/robot/model.h"

#include <cmath>

namespace pumatune::robot {
namespace {

Transform TransXZ(double a, double d) { return {Matrix3::Identity(), Vector3(a, 0, d)}; }

// The constant part of standard DH row i that follows RotZ(q[i]): TransZ(d) · TransX(a) ·
// RotX(alpha).
Transform StandardPost(const LinkDescription& l) { return {RotX(l.alpha), Vector3(l.a, 0, l.d)}; }

}  // namespace

Model BuildModel(const ModelDescription& description, const Features& features,
                 RigidBodyTerms closed_form) {
  Model model;
  model.name_ = description.name;
  model.base_ = TransXZ(0, description.base_height);
  model.gravity_ = Vector3(0, 0, -description.g);
  model.w_s_ = description.w_s;
  model.features_ = features;

  for (int i = 0; i < kDof; ++i) {
    const LinkDescription& l = description.links[i];
    // Body frame i is the frame that turns with q[i]; `link_in_body` places the link's DH frame,
    // in which the table gives the COM and inertia, in body frame i.
    Transform link_in_body;
    if (description.convention == DhConvention::kModified) {
      // RotZ(q) and TransZ(d) commute, so body frame i is DH frame i:
      // X_tree = RotX(alpha[i-1]) · TransX(a[i-1]) · TransZ(d[i]).
      model.X_tree_[i] = Transform{RotX(l.alpha), Vector3(l.a, 0, 0)} * TransXZ(0, l.d);
    } else {
      // Body frame i is DH frame i-1 turned by q[i]; X_tree is the previous row's constant part.
      model.X_tree_[i] = i == 0 ? Transform{} : StandardPost(description.links[i - 1]);
      link_in_body = StandardPost(l);
    }

    const Vector3 c = link_in_body.R * l.r + link_in_body.p;
    const Matrix3 I_c = link_in_body.R * l.I.asDiagonal() * link_in_body.R.transpose();
    model.mass_[i] = l.m;
    model.h_[i] = l.m * c;
    // Parallel-axis theorem: I_O = I_c − m [c]× [c]×.
    model.I_O_[i] = I_c - l.m * Skew(c) * Skew(c);

    model.Im_[i] = features.armature ? l.Jm * l.G * l.G : 0.0;
    model.b_[i] = features.friction ? l.b : 0.0;
    model.tau_c_pos_[i] = features.friction ? l.tau_c_pos : 0.0;
    model.tau_c_neg_[i] = features.friction ? l.tau_c_neg : 0.0;
    model.tau_max_[i] = l.tau_max;
    model.q_min_[i] = l.q_min;
    model.q_max_[i] = l.q_max;
  }
  if (description.convention == DhConvention::kStandard) {
    model.tool_ = StandardPost(description.links[kDof - 1]);
  }
  model.closed_form_ = closed_form;
  return model;
}

Model Model::WithGenericDynamics() const {
  Model generic = *this;
  generic.closed_form_ = nullptr;
  generic.rigid_body_scale_ = 1;
  return generic;
}

}  // namespace pumatune::robot

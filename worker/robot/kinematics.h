// Forward kinematics and the geometric Jacobian of the flange. SI units: m, rad.
#pragma once

#include "worker/robot/data.h"
#include "worker/robot/model.h"

namespace pumatune::robot {

// Fills data.X with the joint placements at q (6). Every algorithm below starts with it.
void ComputeJointPlacements(const Model& model, Data& data, const Vector6& q);

// Fills data.oMi and data.oMf, the body and flange poses in the world frame at q (6).
void ForwardKinematics(const Model& model, Data& data, const Vector6& q);

// The flange pose in the world frame at q.
Transform FlangePose(const Model& model, const Vector6& q);

// Geometric Jacobian J (6×6) of the flange origin in the world frame: [v; ω] = J(q) qd.
// Column i is [z_i × (p_flange − p_i); z_i] for the joint axis z_i through p_i.
Jacobian FlangeJacobian(const Model& model, const Vector6& q);

}  // namespace pumatune::robot

// Fixed-size Eigen types for a six-joint serial arm. SI units: m, kg, s, rad, N·m.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace pumatune::robot {

inline constexpr int kDof = 6;

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;
using Vector6 = Eigen::Matrix<double, kDof, 1>;
using Matrix6 = Eigen::Matrix<double, kDof, kDof>;
// Geometric Jacobian of the flange in the world frame: rows 0-2 linear velocity (m/s per rad/s),
// rows 3-5 angular velocity (rad/s per rad/s).
using Jacobian = Eigen::Matrix<double, 6, kDof>;

// A rigid transform x_parent = R x_child + p.
struct Transform {
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();

  Transform operator*(const Transform& other) const { return {R * other.R, R * other.p + p}; }
};

// A wrench applied by the environment on the flange: force (N) at the flange origin and moment
// (N·m), both in world coordinates.
struct Wrench {
  Vector3 force = Vector3::Zero();
  Vector3 moment = Vector3::Zero();
};

inline Matrix3 RotX(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3 R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

inline Matrix3 Skew(const Vector3& v) {
  Matrix3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace pumatune::robot

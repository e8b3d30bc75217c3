#pragma once
// Internal: small rotation helpers (not installed).

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace rotor::structure::detail {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

// Rotation matrix of a rotation vector (exponential map).
inline Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix();
}

// Rotation vector of a rotation matrix (logarithm map), |result| <= pi.
inline Eigen::Vector3d rotation_log(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

inline Eigen::Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
inline Eigen::Matrix3d rot_y(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

}  // namespace rotor::structure::detail

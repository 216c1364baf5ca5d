#pragma once
// Small Lie-group and projection helpers shared by every estimator.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace lmsckf {

/// [v]x, so that skew(a) * b == a.cross(b).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

/// SO(3) exponential (Rodrigues): rotation of angle |phi| about phi/|phi|.
inline Eigen::Matrix3d expSO3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-10) return Eigen::Matrix3d::Identity() + skew(phi);
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

/// SO(3) logarithm; inverse of expSO3 for angles below pi.
inline Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// d pi(p) / d p of the normalized pinhole projection pi(p) = (x/z, y/z).
inline Eigen::Matrix<double, 2, 3> projectionJacobian(const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 2, 3> J;
  J << 1.0 / p.z(), 0.0, -p.x() / (p.z() * p.z()), 0.0, 1.0 / p.z(), -p.y() / (p.z() * p.z());
  return J;
}

/// Symmetrize a covariance in place (guards against round-off asymmetry).
template <typename Derived>
inline void symmetrize(Eigen::MatrixBase<Derived>& P) {
  P = 0.5 * (P + P.transpose()).eval();
}

}  // namespace lmsckf

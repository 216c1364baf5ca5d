#include "bias/attitude_kinematics.h"

#include <cmath>

#include "common/math.h"

namespace lmsckf::bias {

Matrix4x3d xiMatrix(const Eigen::Vector4d& q) {
  Matrix4x3d X;
  X.topRows<3>() = q(3) * Eigen::Matrix3d::Identity() + skew(q.head<3>());
  X.bottomRows<1>() = -q.head<3>().transpose();
  return X;
}

Eigen::Vector4d integrateQuaternion(const Eigen::Vector4d& q, const Eigen::Vector3d& w, double dt) {
  const double n = w.norm();
  const double half = 0.5 * n * dt;
  // sin(half)/n -> dt/2 as n -> 0 (series keeps full precision there).
  const double s_over_n = (n > 1e-8) ? std::sin(half) / n : 0.5 * dt * (1.0 - half * half / 6.0);
  return std::cos(half) * q + s_over_n * (omegaMatrix(w) * q);
}

Matrix4x3d integrateQuaternionRateJacobian(const Eigen::Vector4d& q, const Eigen::Vector3d& w, double dt) {
  // q' = c(n) q + s(n)/n Xi(q) w with n = |w|, c = cos(n dt/2), s = sin(n dt/2).
  const double n = w.norm();
  const double half = 0.5 * n * dt;
  const Matrix4x3d X = xiMatrix(q);
  if (n < 1e-8) {
    // Limits: dc/dw = -(dt^2/4) w, d(s/n)/dw = O(n) -> first-order terms only.
    return -0.25 * dt * dt * q * w.transpose() + 0.5 * dt * X;
  }
  const double c = std::cos(half), s = std::sin(half);
  const Eigen::Vector3d u = w / n;
  const Eigen::RowVector3d dc_dw = -s * 0.5 * dt * u.transpose();
  const Eigen::RowVector3d dson_dw = (c * 0.5 * dt / n - s / (n * n)) * u.transpose();
  return q * dc_dw + (X * w) * dson_dw + (s / n) * X;
}

Matrix7d paperTransitionJacobian(const Vector7d& x, const Eigen::Vector3d& gyro, double dt) {
  const Eigen::Vector4d q = x.head<4>();
  const Eigen::Vector3d w_hat = gyro - x.tail<3>();
  const double n = w_hat.norm();
  const double half = 0.5 * n * dt;
  const double s_over_n = (n > 1e-8) ? std::sin(half) / n : 0.5 * dt;
  Matrix7d G = Matrix7d::Identity();
  G.topLeftCorner<4, 4>() = std::cos(half) * Eigen::Matrix4d::Identity() + s_over_n * omegaMatrix(w_hat);
  G.topRightCorner<4, 3>() = -integrateQuaternionRateJacobian(q, w_hat, dt);
  return G;
}

Matrix7d paperTransitionJacobianFirstOrder(const Vector7d& x, const Eigen::Vector3d& gyro, double dt) {
  Matrix7d G = Matrix7d::Identity();
  G.topLeftCorner<4, 4>() += 0.5 * dt * omegaMatrix(gyro - x.tail<3>());
  G.topRightCorner<4, 3>() = -0.5 * dt * xiMatrix(x.head<4>());
  return G;
}

Eigen::Vector3d predictedGravity(const Eigen::Vector4d& q, double g) {
  const double q1 = q(0), q2 = q(1), q3 = q(2), q4 = q(3);
  return g * Eigen::Vector3d(2.0 * (q1 * q3 - q4 * q2), 2.0 * (q2 * q3 + q4 * q1), 2.0 * q4 * q4 - 1.0 + 2.0 * q3 * q3);
}

Matrix3x7d paperMeasurementJacobian(const Eigen::Vector4d& q, double g) {
  const double q1 = q(0), q2 = q(1), q3 = q(2), q4 = q(3);
  Matrix3x7d H = Matrix3x7d::Zero();
  H.row(0).head<4>() << 2.0 * q3, -2.0 * q4, 2.0 * q1, -2.0 * q2;
  H.row(1).head<4>() << 2.0 * q4, 2.0 * q3, 2.0 * q2, 2.0 * q1;
  H.row(2).head<4>() << 0.0, 0.0, 4.0 * q3, 4.0 * q4;
  return g * H;
}

Eigen::Vector4d zeroQ3AndNormalize(const Eigen::Vector4d& q, Eigen::Matrix4d* jacobian) {
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
  S(2, 2) = 0.0;
  const Eigen::Vector4d p = S * q;
  const double n = p.norm();
  if (n < 1e-12) {
    // Pure 180-degree yaw: nothing left to keep; identity is the tilt-free answer.
    if (jacobian) jacobian->setZero();
    return Eigen::Vector4d(0, 0, 0, 1);
  }
  Eigen::Vector4d u = p / n;
  if (jacobian) *jacobian = (Eigen::Matrix4d::Identity() - u * u.transpose()) * S / n;
  return u;
}

Matrix6d errorStateTransition(const Eigen::Vector3d& w_hat, double dt) {
  const Eigen::Vector3d phi = w_hat * dt;
  const Eigen::Matrix3d S = skew(phi);
  Matrix6d F = Matrix6d::Identity();
  F.topLeftCorner<3, 3>() = expSO3(-phi);
  F.topRightCorner<3, 3>() = -dt * (Eigen::Matrix3d::Identity() - 0.5 * S + S * S / 6.0);
  return F;
}

Eigen::Vector4d tiltFromAccelerometer(const Eigen::Vector3d& acc) {
  // C(q) e_z = a_n. The rotation axis k of the minimal rotation is normal to
  // both; an axis is the same vector in both frames, and k_z = 0 -> q3 = 0.
  const Eigen::Vector3d a_n = acc.normalized();
  const Eigen::Vector3d e_z(0, 0, 1);
  // JPL C(q) = R(-angle about k) in the active sense: C(q) v rotates v by
  // -angle about k. We need C(q) e_z = a_n, i.e. rotate e_z onto a_n by
  // +angle about (e_z x a_n) -> JPL axis is -(e_z x a_n) = a_n x e_z.
  Eigen::Vector3d axis = a_n.cross(e_z);
  const double s = axis.norm();
  const double c = a_n.dot(e_z);
  if (s < 1e-12) {
    return c > 0 ? Eigen::Vector4d(0, 0, 0, 1) : Eigen::Vector4d(1, 0, 0, 0);  // upside down: 180 deg about x
  }
  axis /= s;
  const double angle = std::atan2(s, c);
  Eigen::Vector4d q;
  q << std::sin(0.5 * angle) * axis, std::cos(0.5 * angle);
  return q;
}

}  // namespace lmsckf::bias

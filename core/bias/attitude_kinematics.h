#pragma once
// Attitude kinematics and Jacobians of the gyro-bias filter (paper Sec. 3.2).
//
// Frames. The paper's q_GI ("from the world G to the IMU I") is, in this
// code base's naming, q_I_G: C(q_I_G) = R_I_G maps world vectors into the IMU
// frame, so gravity seen by the IMU is C(q_I_G) * g_G with g_G = (0, 0, g)
// (world z up). An accelerometer at rest measures specific force, which is
// +g_G in the world (it pushes up against gravity), i.e. z = C(q_I_G) g_G.
//
// Quaternion numbers are JPL [q1 q2 q3 q4] = [x y z w] (vector first). The
// paper-mode filter keeps them as a raw Vector4d so that the 7x7 covariance
// stays attached to the same four numbers (JplQuaternion sign-fixes w >= 0).
#include <Eigen/Core>

#include "common/jpl_quaternion.h"

namespace lmsckf::bias {

using Vector7d = Eigen::Matrix<double, 7, 1>;
using Matrix7d = Eigen::Matrix<double, 7, 7>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix3x7d = Eigen::Matrix<double, 3, 7>;
using Matrix4x3d = Eigen::Matrix<double, 4, 3>;

/// Xi(q) (the paper's L(q) of eq. (13)): Omega(w) q = Xi(q) w, and a
/// small-angle error q = dq(dtheta) (x) q_hat gives q ≈ q_hat + 1/2 Xi(q_hat) dtheta.
Matrix4x3d xiMatrix(const Eigen::Vector4d& q_xyzw);

/// Closed-form zeroth-order integration of eq. (9), q_dot = 1/2 Omega(w) q,
/// for a rate held constant over dt (Trawny eq. 121):
///   q(t+dt) = [cos(|w|dt/2) I + sin(|w|dt/2)/|w| Omega(w)] q(t).
Eigen::Vector4d integrateQuaternion(const Eigen::Vector4d& q_xyzw, const Eigen::Vector3d& w_radps, double dt_s);
/// d integrateQuaternion / d w (4x3), exact (not the first-order eq. (12) form).
Matrix4x3d integrateQuaternionRateJacobian(const Eigen::Vector4d& q_xyzw, const Eigen::Vector3d& w_radps, double dt_s);

/// Paper mode, eq. (12): x = [q (4), b_g (3)], x_{k+1} = f(x_k, w_k) with
/// f = [integrateQuaternion(q, w - b, dt); b]. Returns the exact Jacobian
/// G = df/dx (for small dt it equals the paper's
/// [I + dt/2 Omega(w - b), -dt/2 Xi(q); 0, I]).
Matrix7d paperTransitionJacobian(const Vector7d& x, const Eigen::Vector3d& gyro_radps, double dt_s);
/// The paper's first-order form of G (eq. (12)) for comparison/tests.
Matrix7d paperTransitionJacobianFirstOrder(const Vector7d& x, const Eigen::Vector3d& gyro_radps, double dt_s);

/// Predicted measurement of eq. (10)-(11): h(q) = C(q) (0, 0, g), written in
/// the quaternion's four numbers exactly as eq. (11)'s third column:
///   h = g [2(q1 q3 - q4 q2), 2(q2 q3 + q4 q1), 2 q4^2 - 1 + 2 q3^2].
Eigen::Vector3d predictedGravity(const Eigen::Vector4d& q_xyzw, double g_mps2);
/// H = dh/dx (3x7) of eq. (12) for that h (bias columns zero).
Matrix3x7d paperMeasurementJacobian(const Eigen::Vector4d& q_xyzw, double g_mps2);

/// The paper's post-update step: q3 := 0, renormalize. Returns the new q and
/// its Jacobian (4x4) so the covariance can follow: P_qq <- J P_qq J^T.
Eigen::Vector4d zeroQ3AndNormalize(const Eigen::Vector4d& q_xyzw, Eigen::Matrix4d* jacobian);

/// Error-state mode: error dtheta in I (q = dq(dtheta) (x) q_hat, JPL) and db.
/// Transition of [dtheta; db] over one step with the rate w_hat = w - b_hat:
///   dtheta' = C(exp(w_hat dt)) dtheta - J(w_hat dt) dt db,   db' = db
/// with C = exp(-[w_hat dt]x) and J = I - 1/2 [w_hat dt]x + 1/6 [w_hat dt]x^2.
Matrix6d errorStateTransition(const Eigen::Vector3d& w_hat_radps, double dt_s);

/// The tilt-only JPL quaternion q_I_G (zero yaw: q3 = 0) whose C(q) maps the
/// world up axis onto the measured specific-force direction acc/|acc|.
Eigen::Vector4d tiltFromAccelerometer(const Eigen::Vector3d& acc_mps2);

}  // namespace lmsckf::bias

// Jacobians of the bias filter against numerical differentiation, and the
// frame conventions (C(q_I_G) maps world gravity into the IMU frame).
#include <gtest/gtest.h>

#include "bias/attitude_kinematics.h"
#include "common/jpl_quaternion.h"
#include "common/math.h"

using namespace lmsckf;
using namespace lmsckf::bias;

namespace {
Eigen::Vector4d someQuaternion() {
  return JplQuaternion::fromRotationVector(Eigen::Vector3d(0.4, -1.2, 0.7)).coeffs();
}
}  // namespace

TEST(AttitudeKinematics, PredictedGravityIsCOfQTimesG) {
  const Eigen::Vector4d q = someQuaternion();
  const Eigen::Vector3d expected = JplQuaternion(q).toRotationMatrix() * Eigen::Vector3d(0, 0, 9.81);
  EXPECT_LT((predictedGravity(q, 9.81) - expected).norm(), 1e-12);
}

TEST(AttitudeKinematics, TiltFromAccelerometerMapsUpOntoTheMeasurement) {
  for (const Eigen::Vector3d& a : {Eigen::Vector3d(9.07, 0.12, -3.69), Eigen::Vector3d(0.1, -0.2, 9.8),
                                   Eigen::Vector3d(-3, 4, -8), Eigen::Vector3d(0, 0, 9.81)}) {
    const Eigen::Vector4d q = tiltFromAccelerometer(a);
    EXPECT_NEAR(q(2), 0.0, 1e-12);  // zero yaw: the paper's q3 = 0 convention
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_LT((predictedGravity(q, 1.0) - a.normalized()).norm(), 1e-12) << a.transpose();
  }
}

TEST(AttitudeKinematics, ClosedFormIntegrationMatchesFineSteps) {
  const Eigen::Vector4d q0 = someQuaternion();
  const Eigen::Vector3d w(0.8, -0.3, 1.5);
  const double dt = 0.05;
  Eigen::Vector4d q = q0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) q += 0.5 * dt / n * omegaMatrix(w) * q;  // Euler on q_dot = 1/2 Omega q (eq. 9)
  const Eigen::Vector4d qc = integrateQuaternion(q0, w, dt);
  EXPECT_LT((qc - q).norm(), 1e-5);
  EXPECT_NEAR(qc.norm(), 1.0, 1e-12);
  // Physical meaning for JPL q_I_G: a positive rate about I's z turns the
  // world's x axis, seen in I, by -angle about z.
  const Eigen::Vector4d qz = integrateQuaternion(Eigen::Vector4d(0, 0, 0, 1), Eigen::Vector3d(0, 0, 1.0), 0.1);
  const Eigen::Vector3d x_in_I = JplQuaternion(qz).toRotationMatrix() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_in_I.y(), -std::sin(0.1), 1e-12);
}

TEST(AttitudeKinematics, RateJacobianMatchesNumerical) {
  const Eigen::Vector4d q = someQuaternion();
  for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.8, -0.3, 1.5), Eigen::Vector3d(1e-10, 0, 0)}) {
    const double dt = 0.05, eps = 1e-6;
    const Matrix4x3d J = integrateQuaternionRateJacobian(q, w, dt);
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d(i) = eps;
      const Eigen::Vector4d num = (integrateQuaternion(q, w + d, dt) - integrateQuaternion(q, w - d, dt)) / (2 * eps);
      EXPECT_LT((J.col(i) - num).norm(), 1e-8) << "column " << i << " w " << w.transpose();
    }
  }
}

TEST(AttitudeKinematics, PaperTransitionJacobianMatchesNumerical) {
  Vector7d x;
  x << someQuaternion(), 0.01, -0.02, 0.08;
  const Eigen::Vector3d gyro(0.5, 0.9, -0.4);
  const double dt = 0.02, eps = 1e-6;
  auto f = [&](const Vector7d& s) {
    Vector7d y;
    y << integrateQuaternion(s.head<4>(), gyro - s.tail<3>(), dt), s.tail<3>();
    return y;
  };
  const Matrix7d G = paperTransitionJacobian(x, gyro, dt);
  Matrix7d num;
  for (int i = 0; i < 7; ++i) {
    Vector7d d = Vector7d::Zero();
    d(i) = eps;
    num.col(i) = (f(x + d) - f(x - d)) / (2 * eps);
  }
  EXPECT_LT((G - num).cwiseAbs().maxCoeff(), 1e-8);
  // The paper's first-order eq. (12) agrees to O(dt^2).
  const Matrix7d G1 = paperTransitionJacobianFirstOrder(x, gyro, dt);
  EXPECT_LT((G1 - G).cwiseAbs().maxCoeff(), 2.0 * dt * dt);
  EXPECT_GT((G1 - G).cwiseAbs().maxCoeff(), 1e-6);  // but is not the same matrix
}

TEST(AttitudeKinematics, PaperMeasurementJacobianMatchesNumerical) {
  const Eigen::Vector4d q = someQuaternion();
  const Matrix3x7d H = paperMeasurementJacobian(q, 9.81);
  const double eps = 1e-6;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector4d d = Eigen::Vector4d::Zero();
    d(i) = eps;
    const Eigen::Vector3d num = (predictedGravity(q + d, 9.81) - predictedGravity(q - d, 9.81)) / (2 * eps);
    EXPECT_LT((H.col(i) - num).norm(), 1e-7) << "column " << i;
  }
  EXPECT_EQ(H.rightCols<3>().cwiseAbs().maxCoeff(), 0.0);  // gravity does not see the bias directly
}

TEST(AttitudeKinematics, ZeroQ3JacobianMatchesNumerical) {
  const Eigen::Vector4d q = someQuaternion();
  Eigen::Matrix4d J;
  const Eigen::Vector4d p = zeroQ3AndNormalize(q, &J);
  EXPECT_EQ(p(2), 0.0);
  EXPECT_NEAR(p.norm(), 1.0, 1e-12);
  const double eps = 1e-6;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector4d d = Eigen::Vector4d::Zero();
    d(i) = eps;
    const Eigen::Vector4d num = (zeroQ3AndNormalize(q + d, nullptr) - zeroQ3AndNormalize(q - d, nullptr)) / (2 * eps);
    EXPECT_LT((J.col(i) - num).norm(), 1e-8) << "column " << i;
  }
}

TEST(AttitudeKinematics, ZeroQ3RemovesWorldYawOnlyToFirstOrder) {
  // q = q_tilt (x) q_yaw(psi): the z component is cos(tilt/2) sin(psi/2), so
  // zeroing it removes yaw, but it also turns the tilt axis by ~psi/2: the
  // gravity direction in I moves. This is the paper mode's weakness.
  const Eigen::Vector4d tilt = tiltFromAccelerometer(Eigen::Vector3d(9.07, 0.12, -3.69));  // EuRoC-like, ~112 deg
  const double psi = 0.01;
  const JplQuaternion q = JplQuaternion(tilt) * JplQuaternion::fromRotationVector(Eigen::Vector3d(0, 0, psi));
  const Eigen::Vector3d u_before = predictedGravity(q.coeffs(), 1.0);
  const Eigen::Vector3d u_after = predictedGravity(zeroQ3AndNormalize(q.coeffs(), nullptr), 1.0);
  const double moved = std::acos(std::min(1.0, u_before.dot(u_after)));
  EXPECT_GT(moved, 0.2 * psi);  // first order in psi: a real tilt error per reset
  EXPECT_LT(moved, 1.0 * psi);
}

TEST(AttitudeKinematics, ErrorStateTransitionMatchesNumerical) {
  // True q = dq(dtheta) (x) q_hat, b = b_hat + db; propagate both; the
  // resulting error must be F [dtheta; db] to first order.
  const Eigen::Vector4d q_hat = someQuaternion();
  const Eigen::Vector3d b_hat(0.01, -0.02, 0.08), gyro(0.9, -1.4, 0.6);
  const double dt = 0.05, eps = 1e-6;
  const Matrix6d F = errorStateTransition(gyro - b_hat, dt);
  const Eigen::Vector4d q_hat1 = integrateQuaternion(q_hat, gyro - b_hat, dt);
  for (int i = 0; i < 6; ++i) {
    Eigen::Matrix<double, 6, 1> dx = Eigen::Matrix<double, 6, 1>::Zero();
    dx(i) = eps;
    const JplQuaternion q_true = JplQuaternion::fromSmallAngle(dx.head<3>()) * JplQuaternion(q_hat);
    const Eigen::Vector4d q1 = integrateQuaternion(q_true.coeffs(), gyro - (b_hat + dx.tail<3>()), dt);
    const JplQuaternion dq = JplQuaternion(q1) * JplQuaternion(q_hat1).inverse();
    const Eigen::Vector3d dtheta1 = 2.0 * dq.coeffs().head<3>() / dq.w();
    EXPECT_LT((dtheta1 / eps - F.block<3, 6>(0, 0).col(i)).norm(), 1e-4) << "column " << i;
  }
}

TEST(AttitudeKinematics, ErrorStateMeasurementJacobianMatchesNumerical) {
  const Eigen::Vector4d q_hat = someQuaternion();
  const Eigen::Vector3d h = predictedGravity(q_hat, 9.81);
  const Eigen::Matrix3d H = skew(h);  // the filter's H_theta
  const double eps = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(i) = eps;
    const auto qp = (JplQuaternion::fromSmallAngle(d) * JplQuaternion(q_hat)).coeffs();
    const auto qm = (JplQuaternion::fromSmallAngle(-d) * JplQuaternion(q_hat)).coeffs();
    const Eigen::Vector3d num = (predictedGravity(qp, 9.81) - predictedGravity(qm, 9.81)) / (2 * eps);
    EXPECT_LT((H.col(i) - num).norm(), 1e-7) << "column " << i;
  }
  // The gravity direction itself is the null direction (yaw).
  EXPECT_LT((H * h.normalized()).norm(), 1e-12);
}

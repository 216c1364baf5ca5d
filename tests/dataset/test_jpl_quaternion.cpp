#include <gtest/gtest.h>

#include "common/jpl_quaternion.h"

namespace lmsckf {
namespace {

Eigen::Matrix3d randomRotation(int i) {
  return Eigen::AngleAxisd(0.3 + 0.4 * i, Eigen::Vector3d(1.0, -0.5 * i, 0.2 + i).normalized()).toRotationMatrix();
}

TEST(JplQuaternion, RotationMatrixRoundTrip) {
  for (int i = 0; i < 5; ++i) {
    const Eigen::Matrix3d R = randomRotation(i);
    EXPECT_LT((JplQuaternion::fromRotationMatrix(R).toRotationMatrix() - R).norm(), 1e-12);
  }
}

TEST(JplQuaternion, ProductComposesLikeRotationMatrices) {
  const JplQuaternion q = JplQuaternion::fromRotationMatrix(randomRotation(1));
  const JplQuaternion p = JplQuaternion::fromRotationMatrix(randomRotation(2));
  EXPECT_LT(((q * p).toRotationMatrix() - q.toRotationMatrix() * p.toRotationMatrix()).norm(), 1e-12);
}

TEST(JplQuaternion, HamiltonConversionRotatesTheSameWay) {
  const Eigen::Matrix3d R = randomRotation(3);
  const JplQuaternion q = JplQuaternion::fromRotationMatrix(R);
  const Eigen::Vector3d v(0.3, -1.0, 2.0);
  EXPECT_LT((q.toHamilton() * v - R * v).norm(), 1e-12);
  EXPECT_LT((JplQuaternion::fromHamilton(q.toHamilton()).coeffs() - q.coeffs()).norm(), 1e-12);
}

TEST(JplQuaternion, SmallAngleErrorConvention) {
  // q = dq ⊗ q_hat with dq = [dtheta/2; 1] gives C(q) ≈ (I - [dtheta]x) C(q_hat).
  const JplQuaternion q_hat = JplQuaternion::fromRotationMatrix(randomRotation(4));
  const Eigen::Vector3d dtheta(1e-4, -2e-4, 3e-4);
  const Eigen::Matrix3d C = (JplQuaternion::fromSmallAngle(dtheta) * q_hat).toRotationMatrix();
  const Eigen::Matrix3d expected = (Eigen::Matrix3d::Identity() - skew(dtheta)) * q_hat.toRotationMatrix();
  EXPECT_LT((C - expected).norm(), 1e-7);
}

TEST(JplQuaternion, OmegaKinematicsMatchRotationRate) {
  // d/dt C(q_I_G) = -[w]x C(q_I_G) for body rate w (JPL, Trawny eq. 108).
  const JplQuaternion q = JplQuaternion::fromRotationMatrix(randomRotation(0));
  const Eigen::Vector3d w(0.2, -0.1, 0.5);
  const double dt = 1e-6;
  const JplQuaternion q2(q.coeffs() + 0.5 * dt * omegaMatrix(w) * q.coeffs());
  const Eigen::Matrix3d dC = (q2.toRotationMatrix() - q.toRotationMatrix()) / dt;
  EXPECT_LT((dC + skew(w) * q.toRotationMatrix()).norm(), 1e-5);
}

}  // namespace
}  // namespace lmsckf

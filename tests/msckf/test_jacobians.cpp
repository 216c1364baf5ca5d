// Analytic Jacobians against numerical differentiation; null-space projection.
#include <gtest/gtest.h>

#include "common/math.h"
#include "dataset/calibration.h"
#include "msckf/augmentation.h"
#include "msckf/chi2.h"
#include "msckf/propagation.h"
#include "msckf/update.h"

namespace lmsckf::msckf {
namespace {

ImuState someImuState() {
  ImuState s;
  s.q_I_G = JplQuaternion::fromRotationVector(Eigen::Vector3d(0.3, -0.7, 1.1));
  s.b_g = Eigen::Vector3d(0.01, -0.02, 0.005);
  s.v_G_I = Eigen::Vector3d(0.5, -0.3, 0.2);
  s.b_a = Eigen::Vector3d(0.05, 0.02, -0.04);
  s.p_G_I = Eigen::Vector3d(1.0, 2.0, -0.5);
  s.q_C0_I = JplQuaternion::fromRotationVector(Eigen::Vector3d(1.5, 0.1, -0.2));
  s.p_I_C0 = Eigen::Vector3d(-0.02, 0.06, 0.01);
  s.q_I_G_null = s.q_I_G;
  return s;
}

// x ⊕ dx on the IMU state (the error definition of state.h).
ImuState perturb(ImuState s, const Eigen::Matrix<double, kImuDim, 1>& d) {
  s.q_I_G = JplQuaternion::fromSmallAngle(d.segment<3>(kTheta)) * s.q_I_G;
  s.b_g += d.segment<3>(kBg);
  s.v_G_I += d.segment<3>(kVel);
  s.b_a += d.segment<3>(kBa);
  s.p_G_I += d.segment<3>(kPos);
  s.q_C0_I = JplQuaternion::fromSmallAngle(d.segment<3>(kThetaExt)) * s.q_C0_I;
  s.p_I_C0 += d.segment<3>(kPosExt);
  return s;
}

// Error of a w.r.t. b: R_a = (I - [dth]x) R_b.
Eigen::Vector3d rotError(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return -logSO3(R_a * R_b.transpose());
}

TEST(MsckfJacobians, CloneJacobianMatchesNumeric) {
  const ImuState s = someImuState();
  const auto J = cloneJacobian(s);
  const CamState c0 = cloneFromImu(s, 0);
  const double eps = 1e-6;
  for (int i = 0; i < kImuDim; ++i) {
    Eigen::Matrix<double, kImuDim, 1> d = Eigen::Matrix<double, kImuDim, 1>::Zero();
    d(i) = eps;
    const CamState c = cloneFromImu(perturb(s, d), 0);
    Eigen::Matrix<double, 6, 1> num;
    num << rotError(c.R_C0_G(), c0.R_C0_G()), c.p_G_C0 - c0.p_G_C0;
    EXPECT_LT((num / eps - J.col(i)).norm(), 1e-5) << "column " << i;
  }
}

TEST(MsckfJacobians, ObservationJacobianMatchesNumeric) {
  const StereoCalibration calib = eurocDefaultCalibration();
  const Eigen::Isometry3d T_C1_C0 = calib.T_C1_C0();
  const CamState c = cloneFromImu(someImuState(), 0);
  // A point 3 m in front of cam0.
  const Eigen::Vector3d p_G = c.p_G_C0 + c.R_C0_G().transpose() * Eigen::Vector3d(0.3, -0.2, 3.0);
  StereoObservation z;
  z.has_cam1 = true;
  Eigen::MatrixXd Hx, Hf;
  Eigen::VectorXd r0;
  ASSERT_TRUE(observationJacobian(c, T_C1_C0, p_G, z, false, Eigen::Vector3d(0, 0, -9.81), Hx, Hf, r0));
  const double eps = 1e-7;
  for (int i = 0; i < 9; ++i) {
    CamState cp = c;
    Eigen::Vector3d pp = p_G;
    if (i < 3)
      cp.q_C0_G = JplQuaternion::fromSmallAngle(Eigen::Vector3d::Unit(i) * eps) * cp.q_C0_G;
    else if (i < 6)
      cp.p_G_C0 += Eigen::Vector3d::Unit(i - 3) * eps;
    else
      pp += Eigen::Vector3d::Unit(i - 6) * eps;
    Eigen::MatrixXd a, b;
    Eigen::VectorXd r;
    ASSERT_TRUE(observationJacobian(cp, T_C1_C0, pp, z, false, Eigen::Vector3d(0, 0, -9.81), a, b, r));
    const Eigen::VectorXd num = -(r - r0) / eps;  // r = z - h: dr = -H dx
    const Eigen::VectorXd ana = i < 6 ? Eigen::VectorXd(Hx.col(i)) : Eigen::VectorXd(Hf.col(i - 6));
    EXPECT_LT((num - ana).norm(), 1e-5 * std::max(1.0, ana.norm())) << "column " << i;
  }
}

TEST(MsckfJacobians, TransitionMatrixMatchesNumeric) {
  const ImuState s = someImuState();
  ImuSample a, b;
  a.t_ns = 0;
  b.t_ns = 5000000;  // 5 ms
  a.gyro_radps = b.gyro_radps = Eigen::Vector3d(0.3, -0.5, 0.2);
  a.acc_mps2 = b.acc_mps2 = Eigen::Vector3d(1.0, 9.5, -0.8);
  const Eigen::Vector3d g(0, 0, -9.81);
  Matrix21d F;
  Matrix21x12d G;
  errorStateDynamics(s, a.gyro_radps - s.b_g, a.acc_mps2 - s.b_a, F, G);
  const Matrix21d Phi = transitionMatrix(F, 0.005);
  ImuState e0 = s;
  integrateNominal(e0, a, b, g);
  const double eps = 1e-6;
  for (int i = 0; i < kImuDim; ++i) {
    Eigen::Matrix<double, kImuDim, 1> d = Eigen::Matrix<double, kImuDim, 1>::Zero();
    d(i) = eps;
    ImuState e1 = perturb(s, d);
    integrateNominal(e1, a, b, g);
    Eigen::Matrix<double, kImuDim, 1> num;
    num << rotError(e1.R_I_G(), e0.R_I_G()), e1.b_g - e0.b_g, e1.v_G_I - e0.v_G_I, e1.b_a - e0.b_a, e1.p_G_I - e0.p_G_I,
        rotError(e1.R_C0_I(), e0.R_C0_I()), e1.p_I_C0 - e0.p_I_C0;
    EXPECT_LT((num / eps - Phi.col(i)).norm(), 2e-4) << "column " << i;
  }
}

// Five clones on a short arc, one feature seen by all in both cameras (exact observations).
struct Scene {
  FilterState x;
  Feature f;
  Eigen::Vector3d p_true;
  Eigen::Isometry3d T_C1_C0;
};

Scene makeScene() {
  Scene sc;
  const StereoCalibration calib = eurocDefaultCalibration();
  const Eigen::Isometry3d T_C1_C0 = calib.T_C1_C0();
  FilterState& x = sc.x;
  Feature& f = sc.f;
  f.id = 1;
  const Eigen::Vector3d p_true(4.0, 0.5, 1.2);
  for (int k = 0; k < 5; ++k) {
    ImuState s = someImuState();
    s.q_I_G = JplQuaternion::fromRotationMatrix(
        (Eigen::AngleAxisd(0.05 * k, Eigen::Vector3d::UnitZ()) *
         Eigen::Matrix3d((Eigen::Matrix3d() << 0, 0, 1, 0, -1, 0, 1, 0, 0).finished()))
            .transpose());
    s.q_C0_I = JplQuaternion::fromRotationMatrix(calib.T_C0_I().linear());
    s.p_I_C0 = Eigen::Vector3d(0.0, 0.0, 0.0);
    s.p_G_I = Eigen::Vector3d(0.0, 0.1 * k, 1.0);
    x.imu = s;
    x.P = Eigen::MatrixXd::Identity(x.dim(), x.dim()) * 1e-4;
    augmentState(x, k);
    const CamState& c = x.clones.at(k);
    const Eigen::Vector3d p_C0 = c.R_C0_G() * (p_true - c.p_G_C0);
    const Eigen::Vector3d p_C1 = T_C1_C0 * p_C0;
    StereoObservation z;
    z.xy0 = p_C0.head<2>() / p_C0.z();
    z.has_cam1 = true;
    z.xy1 = p_C1.head<2>() / p_C1.z();
    f.observations[k] = z;
  }
  sc.p_true = p_true;
  sc.T_C1_C0 = T_C1_C0;
  return sc;
}

TEST(MsckfJacobians, NullSpaceProjectedResidualDoesNotDependOnFeaturePosition) {
  Scene sc = makeScene();
  FilterState& x = sc.x;
  Feature& f = sc.f;
  const Eigen::Isometry3d T_C1_C0 = sc.T_C1_C0;
  const Eigen::Vector3d p_true = sc.p_true;
  const std::vector<int64_t> ids = {0, 1, 2, 3, 4};
  const Eigen::Vector3d g(0, 0, -9.81);
  // A wrong feature position (2 cm off): the raw residual is large, the projected one is second order.
  f.p_G = p_true + Eigen::Vector3d(0.02, -0.015, 0.01);
  FeatureJacobian fj;
  ASSERT_TRUE(featureJacobian(f, x, ids, T_C1_C0, false, g, fj));
  double raw = 0.0;
  for (const int64_t id : ids) {
    Eigen::MatrixXd a, b;
    Eigen::VectorXd r;
    observationJacobian(x.clones.at(id), T_C1_C0, f.p_G, f.observations.at(id), false, g, a, b, r);
    raw += r.squaredNorm();
  }
  EXPECT_EQ(fj.r.size(), 4 * 5 - 3);
  EXPECT_GT(std::sqrt(raw), 1e-3);
  EXPECT_LT(fj.r.norm(), 0.02 * std::sqrt(raw));
  // The projected Jacobian has the same rank as before minus nothing: H_o is not zero.
  EXPECT_GT(fj.H.norm(), 1.0);
}

TEST(MsckfJacobians, Chi2GateRejectsACorruptedObservation) {
  Scene sc = makeScene();
  sc.x.P = Eigen::MatrixXd::Identity(sc.x.dim(), sc.x.dim()) * 1e-6;
  const std::vector<int64_t> ids = {0, 1, 2, 3, 4};
  const Eigen::Vector3d g(0, 0, -9.81);
  const double sigma2 = std::pow(1.0 / 458.0, 2);
  const Chi2Table chi2(0.95);
  sc.f.p_G = sc.p_true;
  // Clean but noisy by 1 px in one coordinate: passes the gate.
  sc.f.observations[2].xy0.x() += 1.0 / 458.0;
  FeatureJacobian fj;
  ASSERT_TRUE(featureJacobian(sc.f, sc.x, ids, sc.T_C1_C0, false, g, fj));
  const double clean = mahalanobis(fj, sc.x, sigma2);
  EXPECT_LT(clean, chi2(static_cast<int>(fj.r.size())));
  // The same observation 10 px off: rejected at the 95 % gate with dof = 4*5 - 3.
  sc.f.observations[2].xy0.x() += 9.0 / 458.0;
  ASSERT_TRUE(featureJacobian(sc.f, sc.x, ids, sc.T_C1_C0, false, g, fj));
  const double bad = mahalanobis(fj, sc.x, sigma2);
  std::printf("gate %.2f (dof %d): clean %.2f, 10 px outlier %.2f\n", chi2(static_cast<int>(fj.r.size())),
              static_cast<int>(fj.r.size()), clean, bad);
  EXPECT_GT(bad, chi2(static_cast<int>(fj.r.size())));
}

TEST(MsckfJacobians, CachedGateEqualsTheDenseMahalanobis) {
  Scene sc = makeScene();
  // A correlated, positive-definite covariance (not diagonal: the factor matters).
  const int n = sc.x.dim();
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n) * 1e-3;
  sc.x.P = A * A.transpose() + Eigen::MatrixXd::Identity(n, n) * 1e-6;
  const Eigen::Vector3d g(0, 0, -9.81);
  const double sigma2 = std::pow(1.0 / 458.0, 2);
  sc.f.p_G = sc.p_true;
  sc.f.observations[3].xy0.x() += 3.0 / 458.0;  // a 3 px error: a residual the gate sees
  FeatureGate gate(sc.x, sigma2);
  for (const std::vector<int64_t>& ids :
       {std::vector<int64_t>{0, 1, 2, 3, 4}, std::vector<int64_t>{1, 3, 4}, std::vector<int64_t>{0, 1, 2, 3, 4}}) {
    FeatureJacobian fj;
    ASSERT_TRUE(featureJacobian(sc.f, sc.x, ids, sc.T_C1_C0, true, g, fj));
    const double dense = mahalanobis(fj, sc.x, sigma2);
    EXPECT_GT(dense, 1.0);
    EXPECT_NEAR(gate.mahalanobis(fj), dense, 1e-9 * dense) << ids.size() << " clones";
  }
}

}  // namespace
}  // namespace lmsckf::msckf

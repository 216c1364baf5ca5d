// The state layer: adding a block (here a 1-D time offset, as the initialization issue needs) is one call,
// FilterState::addParam; propagation, augmentation, the visual update and clone removal then work on the
// blocks' ids without any change.
#include <gtest/gtest.h>

#include "common/ekf_update.h"
#include "dataset/calibration.h"
#include "msckf/augmentation.h"
#include "msckf/propagation.h"
#include "msckf/update.h"

namespace lmsckf::msckf {
namespace {

// Four clones on a short arc, one feature seen by all in both cameras, 1e-3 rad / m of noise on cam0.
struct Scene {
  FilterState x;
  FeatureJacobian fj;
};

Scene makeScene(bool with_time_offset) {
  Scene sc;
  const StereoCalibration calib = eurocDefaultCalibration();
  FilterState& x = sc.x;
  x.imu.q_I_G = JplQuaternion::fromRotationMatrix(
      Eigen::Matrix3d((Eigen::Matrix3d() << 0, 0, 1, 0, -1, 0, 1, 0, 0).finished()).transpose());
  x.imu.q_C0_I = JplQuaternion::fromRotationMatrix(calib.T_C0_I().linear());
  x.imu.q_I_G_null = x.imu.q_I_G;
  x.P = Eigen::MatrixXd::Identity(kImuDim, kImuDim) * 1e-4;
  if (with_time_offset) x.addParam("t_d_s", Eigen::VectorXd::Constant(1, 0.002), Eigen::MatrixXd::Constant(1, 1, 1e-6));
  const ImuNoise noise = imuNoiseFrom(calib.imu, MsckfConfig());
  Feature f;
  f.id = 7;
  f.p_G = Eigen::Vector3d(4.0, 0.5, 1.2);
  ImuSample a, b;
  a.acc_mps2 = b.acc_mps2 = x.imu.R_I_G() * Eigen::Vector3d(0.0, 0.2, 9.81);  // gentle acceleration along y
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 20; ++i) {  // 0.1 s at 200 Hz between clones
      a.t_ns = x.imu.t_ns;
      b.t_ns = a.t_ns + 5000000;
      propagate(x, a, b, noise, gravityVector(9.81), true);
    }
    augmentState(x, x.imu.t_ns);
    const CamState& c = x.clones.rbegin()->second;
    const Eigen::Vector3d p_C0 = c.R_C0_G() * (f.p_G - c.p_G_C0), p_C1 = calib.T_C1_C0() * p_C0;
    StereoObservation z;
    z.xy0 = p_C0.head<2>() / p_C0.z() + Eigen::Vector2d(1e-3, -1e-3);
    z.has_cam1 = true;
    z.xy1 = p_C1.head<2>() / p_C1.z();
    f.observations[c.t_ns] = z;
  }
  std::vector<int64_t> ids;
  for (const auto& kv : x.clones) ids.push_back(kv.first);
  EXPECT_TRUE(featureJacobian(f, x, ids, calib.T_C1_C0(), true, gravityVector(9.81), sc.fj));
  return sc;
}

TEST(MsckfState, AddedBlockSitsBetweenImuAndClones) {
  FilterState x;
  x.P = Eigen::MatrixXd::Identity(kImuDim, kImuDim);
  augmentState(x, 10);
  x.P(kImuDim, 0) = x.P(0, kImuDim) = 0.25;  // a clone-IMU correlation that must survive
  const double clone_var = x.P(kImuDim + 3, kImuDim + 3);
  x.addParam("t_d_s", Eigen::VectorXd::Constant(1, 0.003), Eigen::MatrixXd::Constant(1, 1, 4e-6));
  EXPECT_EQ(x.dim(), kImuDim + 1 + kCloneDim);
  EXPECT_EQ(x.paramIndex("t_d_s"), kImuDim);
  EXPECT_EQ(x.paramIndex("absent"), -1);
  EXPECT_EQ(x.cloneBegin(), kImuDim + 1);
  EXPECT_EQ(x.cloneIndex(10), kImuDim + 1);
  EXPECT_DOUBLE_EQ(x.P(kImuDim, kImuDim), 4e-6);
  EXPECT_DOUBLE_EQ(x.P(kImuDim + 1, 0), 0.25);
  EXPECT_DOUBLE_EQ(x.P(0, kImuDim + 1), 0.25);
  EXPECT_DOUBLE_EQ(x.P(kImuDim + 4, kImuDim + 4), clone_var);
  EXPECT_DOUBLE_EQ(x.P.row(kImuDim).cwiseAbs().sum(), 4e-6);
  EXPECT_THROW(x.addParam("t_d_s", Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Identity(1, 1)), std::invalid_argument);

  // A correction reaches each block at its id.
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(x.dim());
  dx(kImuDim) = 0.001;
  dx(kImuDim + 1 + 3) = 0.5;  // clone position x
  const double px = x.clones.at(10).p_G_C0.x();
  x.applyCorrection(dx);
  EXPECT_DOUBLE_EQ(x.param("t_d_s")->value(0), 0.004);
  EXPECT_DOUBLE_EQ(x.clones.at(10).p_G_C0.x(), px + 0.5);

  removeClone(x, 10);
  EXPECT_EQ(x.dim(), kImuDim + 1);
  EXPECT_DOUBLE_EQ(x.P(kImuDim, kImuDim), 4e-6);
}

TEST(MsckfState, UncorrelatedBlockLeavesTheFilterUnchangedAndIsMeasurable) {
  Scene plain = makeScene(false), with = makeScene(true);
  const int i_td = with.x.paramIndex("t_d_s");
  ASSERT_EQ(i_td, kImuDim);
  // No dynamics: propagation and augmentation left its variance and its (zero) correlations alone.
  EXPECT_DOUBLE_EQ(with.x.P(i_td, i_td), 1e-6);
  EXPECT_EQ(with.x.P.row(i_td).cwiseAbs().sum(), 1e-6);

  visualUpdate(plain.x, {plain.fj}, 1e-5);
  visualUpdate(with.x, {with.fj}, 1e-5);
  // The update corrected the IMU and the clones exactly as without the block, and not the block.
  EXPECT_NEAR((plain.x.imu.p_G_I - with.x.imu.p_G_I).norm(), 0.0, 1e-12);
  EXPECT_GT((plain.x.clones.begin()->second.p_G_C0 - makeScene(false).x.clones.begin()->second.p_G_C0).norm(), 1e-6);
  for (const auto& [t, c] : plain.x.clones) EXPECT_NEAR((c.p_G_C0 - with.x.clones.at(t).p_G_C0).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(with.x.param("t_d_s")->value(0), 0.002);
  const int nc = plain.x.dim() - kImuDim;
  EXPECT_LT((plain.x.P.bottomRightCorner(nc, nc) - with.x.P.bottomRightCorner(nc, nc)).norm(), 1e-14);

  // A measurement of the block alone, through the one EKF update: z = 0.001 s with sigma 1e-3 s.
  const Eigen::VectorXd dx =
      ekfUpdate(with.x.P, {{i_td, 1}}, Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Constant(1, 0.001 - 0.002),
                Eigen::MatrixXd::Constant(1, 1, 1e-6));
  with.x.applyCorrection(dx);
  EXPECT_NEAR(with.x.param("t_d_s")->value(0), 0.0015, 1e-15);  // equal weights: the mean
  EXPECT_NEAR(with.x.P(i_td, i_td), 0.5e-6, 1e-20);
  EXPECT_NEAR((plain.x.imu.p_G_I - with.x.imu.p_G_I).norm(), 0.0, 1e-12);
}

// The one EKF update against the textbook Joseph form (I - K H) P (I - K H)^T + K R K^T with K = P H^T S^-1
// and H zero outside the given columns.
TEST(EkfUpdate, MatchesJosephFormOnTheGivenColumns) {
  const int n = 9;
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd P = A * A.transpose() + Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd H_u = Eigen::MatrixXd::Random(3, 5);  // columns 1-2 and 6-8
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, n);
  H.middleCols(1, 2) = H_u.leftCols(2);
  H.middleCols(6, 3) = H_u.rightCols(3);
  const Eigen::VectorXd r = Eigen::VectorXd::Random(3);
  const Eigen::MatrixXd R = Eigen::Vector3d(0.5, 0.2, 0.8).asDiagonal();
  const Eigen::MatrixXd K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
  const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(n, n) - K * H;
  const Eigen::MatrixXd P_joseph = IKH * P * IKH.transpose() + K * R * K.transpose();
  const Eigen::VectorXd dx = ekfUpdate(P, {{1, 2}, {6, 3}}, H_u, r, R);
  EXPECT_LT((dx - K * r).norm(), 1e-12 * (K * r).norm());
  EXPECT_LT((P - P_joseph).norm(), 1e-12 * P_joseph.norm());
  EXPECT_EQ((P - P.transpose()).norm(), 0.0);
}

}  // namespace
}  // namespace lmsckf::msckf

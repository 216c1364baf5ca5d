// Noise-free IMU propagation reproduces the analytic trajectory.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "common/math.h"
#include "msckf/propagation.h"
#include "sim.h"

namespace lmsckf::msckf {
namespace {

TEST(MsckfPropagation, NoiseFreeImuMatchesTruth) {
  test::SimConfig sc;
  sc.duration_s = 10.0;
  sc.imu_noise = false;
  sc.landmarks = 10;
  const StereoCalibration calib = eurocDefaultCalibration();
  const test::Simulator sim(sc, calib);
  FilterState x;
  const test::Truth t0 = sim.truthAtStamp(sim.imu.front().t_ns);
  x.imu.t_ns = sim.imu.front().t_ns;
  x.imu.q_I_G = JplQuaternion::fromRotationMatrix(t0.R_G_I.transpose());
  x.imu.p_G_I = t0.p_G_I;
  x.imu.v_G_I = t0.v_G_I;
  x.imu.b_g = sc.b_g;
  x.imu.b_a = sc.b_a;
  x.imu.q_I_G_null = x.imu.q_I_G;
  x.P = Eigen::MatrixXd::Identity(kImuDim, kImuDim) * 1e-6;
  const ImuNoise noise = imuNoiseFrom(calib.imu, MsckfConfig());
  for (size_t i = 1; i < sim.imu.size(); ++i) propagate(x, sim.imu[i - 1], sim.imu[i], noise, sim.gravity(), true);
  const test::Truth t1 = sim.truthAtStamp(sim.imu.back().t_ns);
  const double dp = (x.imu.p_G_I - t1.p_G_I).norm();
  const double dv = (x.imu.v_G_I - t1.v_G_I).norm();
  const double dth = logSO3(x.imu.R_I_G() * t1.R_G_I).norm();
  std::printf("after %.1f s: position %.2e m, velocity %.2e m/s, attitude %.2e rad\n", sc.duration_s, dp, dv, dth);
  EXPECT_LT(dp, 1e-3);
  EXPECT_LT(dv, 1e-3);
  EXPECT_LT(dth, 1e-5);
  // The covariance stays symmetric positive definite and grows.
  EXPECT_LT((x.P - x.P.transpose()).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(x.P).eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(x.P(kPos, kPos), 1e-6);
}

}  // namespace
}  // namespace lmsckf::msckf

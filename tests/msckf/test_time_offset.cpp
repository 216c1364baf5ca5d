// Online camera-IMU time offset t_d (camera stamp + t_d = IMU time): the clone's Jacobian wrt t_d against
// numerical differentiation of the simulator's analytic motion, and the filter recovering a known offset on
// simulated sequences whose observations are identical and only the stamps shifted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/math.h"
#include "dataset/calibration.h"
#include "msckf/augmentation.h"
#include "msckf/estimator.h"
#include "msckf/update.h"
#include "sim.h"

namespace lmsckf::msckf {
namespace {

ImuState stateAt(const test::Simulator& sim, double t_s, const StereoCalibration& calib) {
  const test::Truth x = sim.truth(t_s);
  ImuState s;
  s.q_I_G = JplQuaternion::fromRotationMatrix(x.R_G_I.transpose());
  s.q_I_G_null = s.q_I_G;
  s.v_G_I = x.v_G_I;
  s.p_G_I = x.p_G_I;
  const Eigen::Isometry3d T_C0_I = calib.T_C0_I();
  s.q_C0_I = JplQuaternion::fromRotationMatrix(T_C0_I.linear());
  s.p_I_C0 = -T_C0_I.linear().transpose() * T_C0_I.translation();
  return s;
}

// Clone error of `moved` relative to `nominal`, in the clone's error definition (q = dq(dtheta) ⊗ q_hat).
Eigen::Matrix<double, 6, 1> cloneError(const CamState& moved, const CamState& nominal) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = -logSO3(moved.R_C0_G() * nominal.R_C0_G().transpose());
  e.tail<3>() = moved.p_G_C0 - nominal.p_G_C0;
  return e;
}

TEST(MsckfTimeOffset, CloneJacobianIsTheCameraMotionAndGivesTheImagePlaneVelocity) {
  const StereoCalibration calib = eurocDefaultCalibration();
  test::SimConfig sc;
  sc.duration_s = 6.0;
  sc.imu_noise = false;
  const test::Simulator sim(sc, calib);
  const double t = 4.0, h = 1e-5;
  const ImuState s = stateAt(sim, t, calib);
  const Eigen::Vector3d w_I = sim.truth(t).w_I;
  const Eigen::Matrix<double, 6, 1> J = cloneTimeOffsetJacobian(s, w_I);
  const Eigen::Matrix<double, 6, 1> num =
      (cloneError(cloneFromImu(stateAt(sim, t + h, calib), 0), cloneFromImu(s, 0)) -
       cloneError(cloneFromImu(stateAt(sim, t - h, calib), 0), cloneFromImu(s, 0))) /
      (2.0 * h);
  EXPECT_GT(J.norm(), 0.3);  // the motion is not trivial: ~0.4 rad/s and ~1 m/s
  EXPECT_LT((J - num).norm(), 1e-6 * J.norm()) << "analytic " << J.transpose() << "\nnumeric " << num.transpose();

  // The measurement Jacobian of an observation wrt t_d (H_clone J_td) is the feature's image-plane velocity.
  const CamState c = cloneFromImu(s, 0);
  const Eigen::Vector3d p_G = c.p_G_C0 + c.R_C0_G().transpose() * Eigen::Vector3d(0.3, -0.2, 3.0);
  StereoObservation z;
  z.has_cam1 = true;
  Eigen::MatrixXd H_x, H_f;
  Eigen::VectorXd r;
  ASSERT_TRUE(observationJacobian(c, calib.T_C1_C0(), p_G, z, false, gravityVector(9.81), H_x, H_f, r));
  auto project = [&](double tt) {
    const CamState ct = cloneFromImu(stateAt(sim, tt, calib), 0);
    const Eigen::Vector3d p0 = ct.R_C0_G() * (p_G - ct.p_G_C0), p1 = calib.T_C1_C0() * p0;
    Eigen::Vector4d uv;
    uv << p0.head<2>() / p0.z(), p1.head<2>() / p1.z();
    return uv;
  };
  const Eigen::Vector4d image_velocity = (project(t + h) - project(t - h)) / (2.0 * h);
  // H_x is the Jacobian of the prediction h(x) (r = z - h(x) ~ H_x dx).
  const Eigen::Vector4d H_td = H_x * J;
  EXPECT_GT(image_velocity.norm(), 0.05);
  EXPECT_LT((H_td - image_velocity).norm(), 1e-5 * image_velocity.norm())
      << "H_td " << H_td.transpose() << "\nd(uv)/dt " << image_velocity.transpose();
}

TEST(MsckfTimeOffset, AugmentationCorrelatesTheCloneWithTd) {
  const StereoCalibration calib = eurocDefaultCalibration();
  test::SimConfig sc;
  sc.duration_s = 6.0;
  const test::Simulator sim(sc, calib);
  FilterState x;
  x.imu = stateAt(sim, 4.0, calib);
  x.P = Eigen::MatrixXd::Identity(kImuDim, kImuDim) * 1e-4;
  x.addParam(kTimeOffsetBlock, Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Constant(1, 1, 1e-4));
  const Eigen::Vector3d w_I = sim.truth(4.0).w_I;
  FilterState plain = x;
  augmentState(plain, 10);
  augmentState(x, 10, CloneTiming{w_I, 0.0, kImuDim});
  const Eigen::Matrix<double, 6, 1> J_td = cloneTimeOffsetJacobian(x.imu, w_I);
  const int c = x.cloneIndex(10);
  // cov(clone, t_d) = J_td var(t_d); the clone's own covariance grows by J_td var J_td^T; the rest is unchanged.
  EXPECT_LT((x.P.block(c, kImuDim, 6, 1) - 1e-4 * J_td).norm(), 1e-15);
  EXPECT_LT((x.P.block<6, 6>(c, c) - plain.P.block<6, 6>(c, c) - 1e-4 * J_td * J_td.transpose()).norm(), 1e-15);
  EXPECT_LT((x.P.block(c, 0, 6, kImuDim) - plain.P.block(c, 0, 6, kImuDim)).norm(), 1e-15);
  EXPECT_EQ((x.P - x.P.transpose()).norm(), 0.0);

  // A capture time 10 ms after the state (the IMU did not reach it yet): the clone is bridged by the camera's
  // motion; to first order: the rest is ~a dt^2 / 2.
  FilterState y = plain;
  augmentState(y, 20, CloneTiming{w_I, 0.010, -1});
  const Eigen::Matrix<double, 6, 1> e = cloneError(y.clones.at(20), cloneFromImu(stateAt(sim, 4.010, calib), 20));
  const Eigen::Matrix<double, 6, 1> e0 = cloneError(y.clones.at(10), cloneFromImu(stateAt(sim, 4.010, calib), 20));
  EXPECT_GT(e0.tail<3>().norm(), 5e-3);  // the camera moved ~1 cm in those 10 ms
  EXPECT_LT(e.tail<3>().norm(), 1e-4);
  EXPECT_LT(e.head<3>().norm(), 3e-5);
  EXPECT_EQ(y.clones.at(20).p_G_C0_null, y.clones.at(20).p_G_C0);
}

struct OffsetRun {
  double rmse_pos_m = 0.0;  ///< against the truth at each odometry stamp (IMU clock)
  double td_s = 0.0;        ///< final estimate
  double td_sigma_s = 0.0;
  double td_at_10s = 0.0;
  int frames = 0;
  int divergences = 0;
};

// The sim's motion (20 s, 1 px, seed 7), started at the true state at the IMU time of the first frame stamp,
// fed as the pipeline feeds it (IMU up to the frame *stamp*, then the frame: a positive t_d makes the filter
// extrapolate the IMU by t_d to reach the capture time).
OffsetRun runWithOffset(double true_td_s, bool estimate, double duration_s = 20.0) {
  const StereoCalibration calib = eurocDefaultCalibration();
  test::SimConfig sc;
  sc.duration_s = duration_s;
  sc.time_offset_s = true_td_s;
  const test::Simulator sim(sc, calib);
  MsckfConfig cfg;
  cfg.time_offset.enabled = estimate;
  Estimator est(calib, cfg);
  size_t k = 0;
  const int64_t t0 = sim.frames[0].t_ns;
  while (k < sim.imu.size() && sim.imu[k].t_ns <= t0) est.addImu(sim.imu[k++]);
  ImuState s0 = stateAt(sim, toSeconds(t0) - 1.0, calib);  // the sim's clock starts at 1 s
  s0.t_ns = t0;
  est.initializeAt(s0);
  OffsetRun res;
  double se = 0.0;
  test::run(
      sim, est,
      [&](size_t i, const OdometryEstimate* o) {
        if (!o) return;
        const test::Truth x = sim.truthAtStamp(o->t_ns);
        se += (x.p_G_I - o->p_W_B).squaredNorm();  // EuRoC body = IMU
        ++res.frames;
        if (toSeconds(sim.frames[i].t_ns - t0) <= 10.0) res.td_at_10s = est.status().time_offset_s;
      },
      0);
  res.rmse_pos_m = std::sqrt(se / std::max(res.frames, 1));
  res.td_s = est.status().time_offset_s;
  res.td_sigma_s = est.status().time_offset_sigma_s;
  res.divergences = est.status().divergences;
  std::printf(
      "true t_d %+.1f ms, estimate %s: t_d %+.3f ms (sigma %.3f ms, at 10 s %+.3f ms), pos RMSE %.4f m, %d "
      "frames\n",
      1e3 * true_td_s, estimate ? "on" : "off", 1e3 * res.td_s, 1e3 * res.td_sigma_s, 1e3 * res.td_at_10s,
      res.rmse_pos_m, res.frames);
  return res;
}

// The reference: no offset, not estimated (the default filter).
const OffsetRun& baseline() {
  static const OffsetRun r = runWithOffset(0.0, false);
  return r;
}

TEST(MsckfTimeOffset, KnownOffsetsAreRecoveredWithin1msAfter20s) {
  const OffsetRun& base = baseline();
  ASSERT_GT(base.frames, 380);
  for (const double td : {0.010, -0.010}) {
    const OffsetRun r = runWithOffset(td, true);
    EXPECT_EQ(r.divergences, 0);
    EXPECT_EQ(r.frames, base.frames);
    EXPECT_NEAR(r.td_s, td, 1e-3);                                // issue 16: within 1 ms after 20 s
    EXPECT_LT(std::abs(r.td_s - td), 3.0 * r.td_sigma_s + 1e-4);  // and consistent with its sigma
    EXPECT_LT(r.td_sigma_s, 1e-3);
    EXPECT_LT(r.rmse_pos_m, 1.1 * base.rmse_pos_m);  // ATE within 10 % of the run without an offset
  }
}

TEST(MsckfTimeOffset, ZeroOffsetStaysNearZeroAndCostsNoAccuracy) {
  const OffsetRun& off = baseline();
  const OffsetRun on = runWithOffset(0.0, true);
  EXPECT_EQ(on.divergences, 0);
  EXPECT_NEAR(on.td_s, 0.0, 1e-3);
  EXPECT_LT(on.rmse_pos_m, 1.1 * off.rmse_pos_m);
}

TEST(MsckfTimeOffset, AnUnestimatedOffsetCostsAccuracy) {
  // Why the block exists: the same +10 ms offset ignored (the clone at the stamp) is a visibly worse filter.
  const OffsetRun& base = baseline();
  const OffsetRun ignored = runWithOffset(0.010, false);
  EXPECT_GT(ignored.rmse_pos_m, 1.3 * base.rmse_pos_m);
}

}  // namespace
}  // namespace lmsckf::msckf

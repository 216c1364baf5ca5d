// Trajectory spline and IMU synthesis: the noise-free IMU integrates back onto
// the ground truth (issue 3: within 1 cm and 0.1 deg over 5 s).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/math.h"
#include "common/test_paths.h"
#include "dataset/calibration.h"
#include "dataset/ground_truth.h"
#include "synth/builtin_trajectories.h"
#include "synth/imu_synth.h"
#include "synth/spline_trajectory.h"

namespace lmsckf::synth {
namespace {

struct NavState {
  Eigen::Quaterniond q_W_B;  // Hamilton
  Eigen::Vector3d v_W, p_W;
};

// d/dt of (q, v, p) for body rate w_B and specific force f_B.
void derivative(const NavState& x, const Eigen::Vector3d& w_B, const Eigen::Vector3d& f_B, Eigen::Vector4d& dq,
                Eigen::Vector3d& dv, Eigen::Vector3d& dp) {
  const Eigen::Quaterniond wq(0.0, w_B.x(), w_B.y(), w_B.z());
  dq = 0.5 * (x.q_W_B * wq).coeffs();
  dv = x.q_W_B.normalized() * f_B + kGravityW;
  dp = x.v_W;
}

NavState add(const NavState& x, double h, const Eigen::Vector4d& dq, const Eigen::Vector3d& dv,
             const Eigen::Vector3d& dp) {
  NavState y;
  y.q_W_B.coeffs() = x.q_W_B.coeffs() + h * dq;
  y.v_W = x.v_W + h * dv;
  y.p_W = x.p_W + h * dp;
  return y;
}

// RK4 over the 200 Hz samples, IMU linearly interpolated at the midpoint.
void integrateImuAndCompare(const SplineTrajectory& traj, double t_begin, double duration, double& max_pos_err,
                            double& max_rot_err_deg) {
  const int n = static_cast<int>(std::round(duration * 200.0));
  std::vector<int64_t> stamps;
  for (int k = 0; k <= n; ++k) stamps.push_back(traj.t0Ns() + toNanoseconds(t_begin + k * 0.005));
  ImuNoiseConfig clean;
  clean.noise = false;
  clean.biases = false;
  const auto imu = synthesizeImu(traj, Eigen::Isometry3d::Identity(), stamps, 200.0, clean, 1);
  const TrajectoryState x0 = traj.evaluate(t_begin);
  NavState x{Eigen::Quaterniond(x0.R_W_B), x0.v_W_B, x0.p_W_B};
  max_pos_err = 0.0, max_rot_err_deg = 0.0;
  for (int k = 0; k < n; ++k) {
    const double h = 0.005;
    const Eigen::Vector3d w0 = imu[k].imu.gyro_radps, w1 = imu[k + 1].imu.gyro_radps;
    const Eigen::Vector3d f0 = imu[k].imu.acc_mps2, f1 = imu[k + 1].imu.acc_mps2;
    const Eigen::Vector3d wm = 0.5 * (w0 + w1), fm = 0.5 * (f0 + f1);
    Eigen::Vector4d q1, q2, q3, q4;
    Eigen::Vector3d v1, v2, v3, v4, p1, p2, p3, p4;
    derivative(x, w0, f0, q1, v1, p1);
    derivative(add(x, 0.5 * h, q1, v1, p1), wm, fm, q2, v2, p2);
    derivative(add(x, 0.5 * h, q2, v2, p2), wm, fm, q3, v3, p3);
    derivative(add(x, h, q3, v3, p3), w1, f1, q4, v4, p4);
    x.q_W_B.coeffs() += h / 6.0 * (q1 + 2.0 * q2 + 2.0 * q3 + q4);
    x.q_W_B.normalize();
    x.v_W += h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
    x.p_W += h / 6.0 * (p1 + 2.0 * p2 + 2.0 * p3 + p4);
    const TrajectoryState gt = traj.evaluate(t_begin + (k + 1) * h);
    max_pos_err = std::max(max_pos_err, (x.p_W - gt.p_W_B).norm());
    const double ang = logSO3(gt.R_W_B.transpose() * x.q_W_B.toRotationMatrix()).norm();
    max_rot_err_deg = std::max(max_rot_err_deg, ang * 180.0 / M_PI);
  }
}

TEST(SynthTrajectory, BuiltinsIntegrateBackWithin1cmAnd0p1Deg) {
  for (const std::string& name : builtinTrajectoryNames()) {
    const auto samples = builtinTrajectory(name, 8.0, 1'000'000'000LL);
    const SplineTrajectory traj = SplineTrajectory::fit(samples, 0.1, samples.front().t_ns, name);
    double pos = 0, rot = 0;
    integrateImuAndCompare(traj, 2.0, 5.0, pos, rot);
    EXPECT_LT(pos, 0.01) << name;
    EXPECT_LT(rot, 0.1) << name;
    std::printf("%s: 5 s noise-free IMU integration error %.2e m, %.2e deg\n", name.c_str(), pos, rot);
  }
}

TEST(SynthTrajectory, RealEurocTrajectoryIntegratesBack) {
  LMSCKF_REQUIRE_SHARED_DATA(data);
  const std::string file = data + "/euroc_groundtruth/V1_02_medium.txt";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " missing";
  const GroundTruth gt = loadGroundTruth(file);
  const SplineTrajectory traj = SplineTrajectory::fit(gt.samples, 0.1, gt.samples.front().t_ns, file);
  // A dynamic part of the flight (V1_02 flies from ~5 s on).
  for (double t0 : {10.0, 30.0, 50.0}) {
    double pos = 0, rot = 0;
    integrateImuAndCompare(traj, t0, 5.0, pos, rot);
    EXPECT_LT(pos, 0.01) << "start " << t0;
    EXPECT_LT(rot, 0.1) << "start " << t0;
    std::printf("V1_02 from %.0f s: 5 s integration error %.2e m, %.2e deg\n", t0, pos, rot);
  }
  // The spline follows the real trajectory closely (it only removes Vicon jitter).
  double max_err = 0.0;
  for (size_t i = 100; i + 100 < gt.samples.size(); i += 7) {
    const double t = static_cast<double>(gt.samples[i].t_ns - traj.t0Ns()) * 1e-9;
    max_err = std::max(max_err, (traj.evaluate(t).p_W_B - gt.samples[i].p_W_B).norm());
  }
  EXPECT_LT(max_err, 0.03);
}

TEST(SynthTrajectory, DerivativesMatchFiniteDifferences) {
  const auto samples = builtinTrajectory("figure8", 6.0, 0);
  const SplineTrajectory traj = SplineTrajectory::fit(samples, 0.1, 0, "figure8");
  const double h = 1e-5;
  for (double t : {1.03, 2.5, 4.77}) {
    const TrajectoryState a = traj.evaluate(t - h), b = traj.evaluate(t + h), x = traj.evaluate(t);
    EXPECT_LT((x.v_W_B - (b.p_W_B - a.p_W_B) / (2 * h)).norm(), 1e-6);
    EXPECT_LT((x.a_W_B - (b.v_W_B - a.v_W_B) / (2 * h)).norm(), 1e-5);
    const Eigen::Vector3d w_fd = logSO3(a.R_W_B.transpose() * b.R_W_B) / (2 * h);
    EXPECT_LT((x.w_B_radps - w_fd).norm(), 1e-6);
    EXPECT_LT((x.dw_B_radps2 - (b.w_B_radps - a.w_B_radps) / (2 * h)).norm(), 1e-4);
  }
  // The fit reproduces the parametric poses closely.
  for (size_t i = 50; i + 50 < samples.size(); i += 13) {
    const TrajectoryState x = traj.evaluate(static_cast<double>(samples[i].t_ns) * 1e-9);
    EXPECT_LT((x.p_W_B - samples[i].p_W_B).norm(), 0.005);
    EXPECT_LT(logSO3(x.R_W_B.transpose() * samples[i].q_W_B_hamilton.toRotationMatrix()).norm(), 0.01);
  }
}

TEST(SynthImu, StaticImuMeasuresGravityAndNoiseHasTheDensity) {
  const auto samples = builtinTrajectory("demo", 4.0, 0);
  const SplineTrajectory traj = SplineTrajectory::fit(samples, 0.1, 0, "demo");
  std::vector<int64_t> stamps;
  for (int k = 0; k < 300; ++k) stamps.push_back(k * 5'000'000LL);  // still phase (first 1.5 s)
  ImuNoiseConfig cfg;
  const auto imu = synthesizeImu(traj, Eigen::Isometry3d::Identity(), stamps, 200.0, cfg, 42);
  // Demo body x points up: specific force +9.81 along x, plus the bias.
  Eigen::Vector3d mean_acc = Eigen::Vector3d::Zero(), mean_gyro = Eigen::Vector3d::Zero();
  for (const auto& s : imu) mean_acc += s.imu.acc_mps2 / 300.0, mean_gyro += s.imu.gyro_radps / 300.0;
  EXPECT_NEAR((mean_acc - imu[0].acc_bias_mps2).norm(), 9.81, 0.02);
  EXPECT_GT(mean_acc.x() - imu[0].acc_bias_mps2.x(), 9.7);
  EXPECT_LT((mean_gyro - imu[150].gyro_bias_radps).norm(), 2e-3);
  // Realistic initial gyro bias: every axis between 0.01 and 0.08 rad/s.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(std::abs(imu[0].gyro_bias_radps(i)), 0.01);
    EXPECT_LE(std::abs(imu[0].gyro_bias_radps(i)), 0.08);
  }
  // Gyro white noise: std of consecutive differences / sqrt(2) = sigma * sqrt(rate).
  double ss = 0.0;
  for (size_t k = 1; k < imu.size(); ++k) ss += (imu[k].imu.gyro_radps - imu[k - 1].imu.gyro_radps).squaredNorm();
  const double sigma = std::sqrt(ss / (3.0 * (imu.size() - 1)) / 2.0);
  EXPECT_NEAR(sigma, cfg.gyro_noise_density * std::sqrt(200.0), 0.15 * cfg.gyro_noise_density * std::sqrt(200.0));
}

}  // namespace
}  // namespace lmsckf::synth

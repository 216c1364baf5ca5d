// Dynamic initialization on clips that start in motion (known answers from the simulator's truth), its
// refusals, and the re-initialization in motion after a forced reset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/math.h"
#include "dataset/calibration.h"
#include "msckf/dynamic_initializer.h"
#include "msckf/estimator.h"
#include "sim.h"

namespace lmsckf::msckf {
namespace {

// The alignment's own answer at the first output: without the replay of the window (ReplayWindow* below), the
// first output is the initializer's state at the newest frame.
MsckfConfig dynamicConfig() {
  MsckfConfig c;
  c.dynamic_init.enabled = true;
  c.dynamic_init.replay_window = false;
  return c;
}

struct DynRun {
  bool initialized = false;
  double init_after_s = -1.0;  ///< first output, seconds after the first frame
  double tilt_err_rad = 0.0;   ///< gravity direction at initialization
  double vel_err_mps = 0.0;    ///< velocity at initialization (compared in the IMU frame: yaw free)
  double bg_err_radps = 0.0;
  double ba_err_mps2 = 0.0;
  double vel_sigma_mps = 0.0;  ///< max 1-sigma of the initial velocity
  double tilt_sigma_rad = 0.0;
  double max_pos_err_m = 0.0;  ///< over the clip, world aligned by position + yaw at initialization
  double rmse_pos_m = 0.0;
  EstimatorStatus at_init, status;
};

// Runs a clip from its first frame; `on_frame` may act on the estimator before frame i (e.g. force a reset).
template <typename F>
DynRun runDynamic(const test::SimConfig& sc, const MsckfConfig& cfg, F before_frame) {
  const test::Simulator sim(sc, eurocDefaultCalibration());
  Estimator est(eurocDefaultCalibration(), cfg);
  DynRun res;
  Eigen::Matrix3d R_G_W = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_G_W = Eigen::Vector3d::Zero();
  double se = 0.0;
  int n = 0;
  size_t k = 0;
  for (size_t i = 0; i < sim.frames.size(); ++i) {
    while (k < sim.imu.size() && sim.imu[k].t_ns <= sim.frames[i].t_ns) est.addImu(sim.imu[k++]);
    before_frame(i, est);
    const auto odo = est.addFeatures(sim.frames[i]);
    if (!odo) continue;
    const test::Truth& x = sim.frame_truth[i];
    const ImuState& s = est.filterState().imu;
    if (!res.initialized) {
      res.initialized = true;
      res.init_after_s = toSeconds(sim.frames[i].t_ns - sim.frames[0].t_ns);
      const Eigen::Matrix3d R_I_G_true = x.R_G_I.transpose();
      res.tilt_err_rad = std::acos(std::min(1.0, (s.R_I_G() * Eigen::Vector3d::UnitZ()).dot(R_I_G_true.col(2))));
      res.vel_err_mps = (s.R_I_G() * s.v_G_I - R_I_G_true * x.v_G_I).norm();
      res.bg_err_radps = (s.b_g - sc.b_g).norm();
      res.ba_err_mps2 = (s.b_a - sc.b_a).norm();
      const Eigen::MatrixXd& P = est.filterState().P;
      res.vel_sigma_mps = std::sqrt(P.block<3, 3>(kVel, kVel).diagonal().maxCoeff());
      const Eigen::Matrix3d P_th_G = s.R_I_G().transpose() * P.block<3, 3>(kTheta, kTheta) * s.R_I_G();
      res.tilt_sigma_rad = std::sqrt(std::max(P_th_G(0, 0), P_th_G(1, 1)));
      res.at_init = est.status();
      const Eigen::Matrix3d R = x.R_G_I * s.R_I_G();
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      R_G_W = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      p_G_W = x.p_G_I - R_G_W * s.p_G_I;
    }
    const double e = (R_G_W.transpose() * (x.p_G_I - p_G_W) - s.p_G_I).norm();
    res.max_pos_err_m = std::max(res.max_pos_err_m, e);
    se += e * e;
    ++n;
  }
  res.rmse_pos_m = std::sqrt(se / std::max(n, 1));
  res.status = est.status();
  return res;
}

DynRun runDynamic(const test::SimConfig& sc, const MsckfConfig& cfg = dynamicConfig()) {
  return runDynamic(sc, cfg, [](size_t, Estimator&) {});
}

void print(const char* name, const DynRun& r) {
  std::printf(
      "%s: init after %.2f s, tilt err %.4f rad (sigma %.4f), vel err %.4f m/s (sigma %.4f), b_g err %.5f rad/s, "
      "b_a err %.3f m/s^2, pos RMSE %.4f m, max %.4f m\n  %s\n",
      name, r.init_after_s, r.tilt_err_rad, r.tilt_sigma_rad, r.vel_err_mps, r.vel_sigma_mps, r.bg_err_radps,
      r.ba_err_mps2, r.rmse_pos_m, r.max_pos_err_m, r.at_init.message.c_str());
}

// A clip that starts in the middle of the motion (no still window, no ramp).
test::SimConfig inMotion(double duration_s) {
  test::SimConfig sc;
  sc.duration_s = duration_s;
  sc.still_s = 0.0;
  sc.ramp_s = 0.0;
  sc.phase_s = 2.0;
  sc.seed = 11;
  return sc;
}

TEST(MsckfDynamicInit, SlowHover) {
  test::SimConfig sc = inMotion(8.0);
  sc.motion_scale = 0.2;
  const DynRun r = runDynamic(sc);
  print("slow hover", r);
  ASSERT_TRUE(r.initialized) << r.status.message;
  EXPECT_EQ(r.at_init.init_mode, "dynamic");
  EXPECT_LT(r.init_after_s, 1.2);
  EXPECT_LT(r.tilt_err_rad, 0.01);
  EXPECT_LT(r.vel_err_mps, 0.03);
  EXPECT_LT(r.bg_err_radps, 0.003);
  EXPECT_LT(r.max_pos_err_m, 0.08);
  EXPECT_EQ(r.status.divergences, 0);
}

TEST(MsckfDynamicInit, FastRotation) {
  test::SimConfig sc = inMotion(8.0);
  sc.rotation_scale = 2.0;
  sc.angular_rate_scale = 2.0;
  const DynRun r = runDynamic(sc);
  print("fast rotation", r);
  ASSERT_TRUE(r.initialized) << r.status.message;
  EXPECT_LT(r.init_after_s, 1.2);
  EXPECT_LT(r.tilt_err_rad, 0.01);
  EXPECT_LT(r.vel_err_mps, 0.08);
  EXPECT_LT(r.bg_err_radps, 0.005);
  EXPECT_LT(r.max_pos_err_m, 0.1);
  EXPECT_EQ(r.status.divergences, 0);
}

// replay_window (the default): the filter starts at the window's first frame and runs through the window's
// frames before its first output, at the same frame as without the replay; its clones then cover the window.
TEST(MsckfDynamicInit, ReplayWindowStartsAtTheFirstFrameAndOutputsAtTheSameFrame) {
  const test::SimConfig sc = inMotion(8.0);
  MsckfConfig on = dynamicConfig();
  on.dynamic_init.replay_window = true;
  EXPECT_TRUE(MsckfConfig().dynamic_init.replay_window);
  const DynRun r_on = runDynamic(sc, on), r_off = runDynamic(sc);
  print("replay on", r_on);
  ASSERT_TRUE(r_on.initialized) << r_on.status.message;
  ASSERT_TRUE(r_off.initialized);
  EXPECT_DOUBLE_EQ(r_on.init_after_s, r_off.init_after_s);
  EXPECT_EQ(r_on.at_init.init_mode, "dynamic");
  EXPECT_EQ(r_off.at_init.window_size, 1);
  EXPECT_GE(r_on.at_init.window_size, 10);  // the window's ~19 frames, less those the window size limit drops
  EXPECT_LT(r_on.tilt_err_rad, 0.01);
  EXPECT_LT(r_on.max_pos_err_m, 0.08);
  EXPECT_EQ(r_on.status.divergences, 0);
}

TEST(MsckfDynamicInit, PureTranslationFixesTheAccBias) {
  // No rotation: b_a and gravity are not separable; b_a is fixed at 0 and that is flagged.
  test::SimConfig sc = inMotion(8.0);
  sc.rotation_scale = 0.0;
  const DynRun r = runDynamic(sc);
  print("pure translation", r);
  ASSERT_TRUE(r.initialized) << r.status.message;
  EXPECT_NE(r.at_init.init_flags.find("b_a"), std::string::npos) << r.at_init.init_flags;
  // The tilt error is then of the order of |b_a| / g (b_a = 0.04 m/s^2 -> 4 mrad).
  EXPECT_LT(r.tilt_err_rad, 0.01);
  EXPECT_LT(r.vel_err_mps, 0.05);
  EXPECT_LT(r.max_pos_err_m, 0.1);
}

TEST(MsckfDynamicInit, NearlyConstantVelocityIsFlaggedOrRefused) {
  test::SimConfig sc = inMotion(5.0);
  sc.motion_scale = 0.0;
  sc.constant_velocity_mps = Eigen::Vector3d(0.0, 0.6, 0.05);
  sc.imu_noise = true;
  // Default: flagged (stereo fixes the scale, so v and g are still observed; b_a is not).
  const DynRun r = runDynamic(sc);
  print("constant velocity", r);
  ASSERT_TRUE(r.initialized) << r.status.message;
  EXPECT_NE(r.at_init.init_flags.find("constant velocity"), std::string::npos) << r.at_init.init_flags;
  EXPECT_LT(r.vel_err_mps, 0.08);
  // refuse_constant_velocity: refused, and the status says why; the still detector (which cannot tell
  // constant velocity from still) does not start a static filter at v = 0 either.
  MsckfConfig cfg = dynamicConfig();
  cfg.dynamic_init.refuse_constant_velocity = true;
  const DynRun q = runDynamic(sc, cfg);
  EXPECT_FALSE(q.initialized);
  EXPECT_NE(q.status.message.find("nearly constant velocity"), std::string::npos) << q.status.message;
}

TEST(MsckfDynamicInit, StaticStaysPreferredWhenStill) {
  test::SimConfig sc;
  sc.duration_s = 5.0;
  sc.still_s = 2.0;
  const DynRun r = runDynamic(sc);
  ASSERT_TRUE(r.initialized);
  EXPECT_EQ(r.at_init.init_mode, "static") << r.at_init.message;
  EXPECT_EQ(r.status.dynamic_inits, 0);
}

TEST(MsckfDynamicInit, RefusesAWindowWithTooFewTracks) {
  test::SimConfig sc = inMotion(3.0);
  sc.landmarks = 12;  // at most 12 track ids (no random track loss): fewer than min_features = 20
  sc.track_end_probability = 0.0;
  const DynRun r = runDynamic(sc);
  EXPECT_FALSE(r.initialized);
  EXPECT_NE(r.status.message.find("too few tracks"), std::string::npos) << r.status.message;
}

TEST(MsckfDynamicInit, RefusesWhenTheImuDoesNotMatchTheImages) {
  // An accelerometer scale error of 20 % (|g| 11.8 m/s^2: the linear alignment's gravity check) and,
  // separately, gyro axes x and z swapped (the residual check; clean windows of these clips give a whitened
  // RMS of 0.85-0.97, this one 1.24, so the check is run at 1.1 instead of the lenient default of 2).
  // No state explains both images and IMU: the window is refused, and no output is produced.
  test::SimConfig sc = inMotion(3.0);
  sc.rotation_scale = 2.0;
  sc.angular_rate_scale = 2.0;
  for (int corruption = 0; corruption < 2; ++corruption) {
    test::Simulator sim(sc, eurocDefaultCalibration());
    for (ImuSample& s : sim.imu) {
      if (corruption == 0) s.acc_mps2 *= 1.2;
      if (corruption == 1) std::swap(s.gyro_radps.x(), s.gyro_radps.z());
    }
    MsckfConfig cfg = dynamicConfig();
    if (corruption == 1) cfg.dynamic_init.max_residual_rms = 1.1;
    Estimator est(eurocDefaultCalibration(), cfg);
    int outputs = 0;
    test::run(sim, est, [&](size_t, const OdometryEstimate* o) { outputs += o ? 1 : 0; });
    std::printf("corruption %d: %s\n", corruption, est.status().message.c_str());
    EXPECT_EQ(outputs, 0) << corruption;
    EXPECT_NE(est.status().message.find("dynamic init: "), std::string::npos) << est.status().message;
  }
}

TEST(MsckfDynamicInit, RefusesAWindowWithAnImuGap) {
  // 0.5 s without IMU (a stalled driver) 0.3 s into a clip that starts in motion, before the first start
  // (0.9 s without a gap): a window that contains the hole would be preintegrated across it by
  // interpolation. The first start must come from a window after it.
  test::Simulator sim(inMotion(4.0), eurocDefaultCalibration());
  const int64_t t_first = sim.frames.front().t_ns;
  const int64_t gap_begin = t_first + toNanoseconds(0.3), gap_end = t_first + toNanoseconds(0.8);
  sim.imu.erase(std::remove_if(sim.imu.begin(), sim.imu.end(),
                               [&](const ImuSample& s) { return s.t_ns > gap_begin && s.t_ns < gap_end; }),
                sim.imu.end());
  Estimator est(eurocDefaultCalibration(), dynamicConfig());
  double init_after_s = -1.0;
  bool gap_refused = false;
  test::run(sim, est, [&](size_t i, const OdometryEstimate* o) {
    gap_refused = gap_refused || est.status().message.find("IMU gap of") != std::string::npos;
    if (o && init_after_s < 0.0) init_after_s = toSeconds(sim.frames[i].t_ns - t_first);
  });
  std::printf("IMU gap [0.3, 0.8] s: first output after %.2f s\n", init_after_s);
  EXPECT_TRUE(gap_refused);
  // One window_s (1 s, the 2 ms tolerance of the window start aside) of frames after the gap.
  EXPECT_GE(init_after_s, 0.8 + 0.95);
  EXPECT_LT(init_after_s, 0.8 + 1.2);
}

TEST(MsckfDynamicInit, ReinitializesInMotionAfterAForcedReset) {
  test::SimConfig sc = inMotion(12.0);
  const test::Simulator sim(sc, eurocDefaultCalibration());
  const size_t reset_at = 120;  // 6 s into the clip
  Eigen::Vector3d p_before = Eigen::Vector3d::Zero();
  double sigma_before = 0.0;
  const DynRun r = runDynamic(sc, dynamicConfig(), [&](size_t i, Estimator& est) {
    if (i != reset_at) return;
    p_before = est.filterState().imu.p_G_I;
    sigma_before = std::sqrt(est.filterState().P.block<3, 3>(kVel, kVel).trace());
    est.forceReset("test: forced reset mid-flight");
    EXPECT_TRUE(est.status().initialized) << est.status().message;
    EXPECT_NE(est.status().message.find("re-initialized in motion"), std::string::npos) << est.status().message;
    EXPECT_NE(est.status().message.find("world frame continued"), std::string::npos) << est.status().message;
    // Continuity: the new state at the last frame is where the last good state was (same frame).
    EXPECT_LT((est.filterState().imu.p_G_I - p_before).norm(), 0.02);
    // ... and the odometry covariance says it restarted: the velocity sigma is back to the alignment's.
    EXPECT_GT(std::sqrt(est.filterState().P.block<3, 3>(kVel, kVel).trace()), sigma_before);
  });
  print("forced reset at 6 s", r);
  ASSERT_TRUE(r.initialized);
  EXPECT_EQ(r.status.resets, 1);
  EXPECT_EQ(r.status.reinits_in_motion, 1);
  EXPECT_EQ(r.status.dynamic_inits, 2);
  EXPECT_EQ(r.status.init_mode, "dynamic");
  // The trajectory stays in one world frame: aligned once at the first initialization, no jump at the reset.
  EXPECT_LT(r.max_pos_err_m, 0.12);
}

TEST(MsckfDynamicInit, AResetAfterAnImuGapKeepsThePoseInsteadOfReinitializingInMotion) {
  // As the backend component does after an IMU gap (> 0.5 s): the first sample after the gap is added, then
  // the filter is reset. The last good state is before the hole: a re-initialization in motion could not
  // continue the world frame across it, so the online reset keeps the pose. The same reset at the same sample
  // without a gap re-initializes in motion.
  for (const bool gap : {false, true}) {
    test::Simulator sim(inMotion(8.0), eurocDefaultCalibration());
    const int64_t t_first = sim.frames.front().t_ns;
    const int64_t gap_begin = t_first + toNanoseconds(4.0), gap_end = t_first + toNanoseconds(4.6);
    if (gap)
      sim.imu.erase(std::remove_if(sim.imu.begin(), sim.imu.end(),
                                   [&](const ImuSample& s) { return s.t_ns > gap_begin && s.t_ns < gap_end; }),
                    sim.imu.end());
    Estimator est(eurocDefaultCalibration(), dynamicConfig());
    size_t k = 0;
    bool reset_done = false;
    for (size_t i = 0; i < sim.frames.size(); ++i) {
      for (; k < sim.imu.size() && sim.imu[k].t_ns <= sim.frames[i].t_ns; ++k) {
        est.addImu(sim.imu[k]);
        if (reset_done || sim.imu[k].t_ns < gap_end) continue;
        ASSERT_TRUE(est.status().initialized);
        const Eigen::Vector3d p_before = est.filterState().imu.p_G_I;
        est.forceReset("test: IMU gap");
        reset_done = true;
        std::printf("gap %d: %s\n", gap, est.status().message.c_str());
        EXPECT_TRUE(est.status().initialized);
        EXPECT_EQ(est.status().init_mode, gap ? "online reset" : "dynamic");
        EXPECT_EQ(est.status().reinits_in_motion, gap ? 0 : 1);
        if (gap) {
          EXPECT_EQ(est.filterState().imu.p_G_I, p_before);
        }
      }
      est.addFeatures(sim.frames[i]);
    }
    EXPECT_TRUE(reset_done);
  }
}

TEST(MsckfDynamicInit, ConfigFromYaml) {
  const MsckfConfig c = MsckfConfig::fromYaml(
      ConfigNode::parse("dynamic_init:\n  enabled: true\n  window_s: 1.5\n  refuse_constant_velocity: true\n"));
  EXPECT_TRUE(c.dynamic_init.enabled);
  EXPECT_DOUBLE_EQ(c.dynamic_init.window_s, 1.5);
  EXPECT_TRUE(c.dynamic_init.refuse_constant_velocity);
  EXPECT_FALSE(MsckfConfig().dynamic_init.enabled);
  EXPECT_THROW(MsckfConfig::fromYaml(ConfigNode::parse("dynamic_init:\n  window: 1.0\n")), ConfigError);
  EXPECT_THROW(MsckfConfig::fromYaml(ConfigNode::parse("dynamic_init:\n  window_s: 0.01\n")), ConfigError);
}

}  // namespace
}  // namespace lmsckf::msckf

// Static initialization: still detection, waiting while moving, gentle
// take-off, gyro bias from the corrector.
#include <gtest/gtest.h>

#include "common/math.h"
#include "dataset/calibration.h"
#include "msckf/estimator.h"
#include "msckf/initialization.h"
#include "sim.h"

namespace lmsckf::msckf {
namespace {

struct InitRun {
  bool initialized = false;
  double init_t_s = -1.0;  ///< sequence time of the initialization
  double max_pos_err_m = 0.0;
  EstimatorStatus status;
  std::string first_message;
};

// Runs from the start with the static initializer; compares the trajectory in
// the estimator's world (gravity-aligned, yaw 0 at the initial pose), aligned
// to the truth by the position and yaw of the truth at the initialization.
InitRun runStatic(const test::SimConfig& sc, const MsckfConfig& cfg = MsckfConfig(),
                  const std::optional<GyroBiasEstimate>& bias = std::nullopt, double bias_rate_hz = 0.0) {
  const test::Simulator sim(sc, eurocDefaultCalibration());
  Estimator est(eurocDefaultCalibration(), cfg);
  InitRun res;
  Eigen::Matrix3d R_G_W = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_G_W = Eigen::Vector3d::Zero();
  int64_t last_bias = 0;
  test::run(sim, est, [&](size_t i, const OdometryEstimate* odo) {
    if (bias && bias_rate_hz > 0.0 && sim.frames[i].t_ns - last_bias >= toNanoseconds(1.0 / bias_rate_hz)) {
      GyroBiasEstimate b = *bias;
      b.t_ns = sim.frames[i].t_ns;
      est.addGyroBias(b);
      last_bias = b.t_ns;
    }
    if (i == 0) res.first_message = est.status().message;
    if (!odo) return;
    const test::Truth& x = sim.frame_truth[i];
    if (!res.initialized) {
      res.initialized = true;
      res.init_t_s = toSeconds(sim.frames[i].t_ns) - 1.0;
      // W = estimator world. R_G_W from the yaw of truth * estimate at init.
      const Eigen::Matrix3d R = x.R_G_I * est.filterState().imu.R_I_G();
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      R_G_W = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      p_G_W = x.p_G_I - R_G_W * est.filterState().imu.p_G_I;
    }
    const Eigen::Vector3d p_W_true = R_G_W.transpose() * (x.p_G_I - p_G_W);
    res.max_pos_err_m = std::max(res.max_pos_err_m, (p_W_true - est.filterState().imu.p_G_I).norm());
  });
  res.status = est.status();
  return res;
}

TEST(MsckfInitialization, DetectsStillWindowAndNotMotion) {
  test::SimConfig sc;
  sc.duration_s = 4.0;
  sc.still_s = 1.5;
  sc.ramp_s = 0.5;
  sc.landmarks = 10;
  const test::Simulator sim(sc, eurocDefaultCalibration());
  ImuBuffer buf;
  for (const ImuSample& s : sim.imu) buf.add(s);
  const MsckfConfig cfg;
  const StillnessReport still =
      detectStillness(buf, sim.imu.front().t_ns + toNanoseconds(1.4), cfg.stillness, cfg.gravity_mps2);
  EXPECT_TRUE(still.enough_data);
  EXPECT_TRUE(still.still) << still.reason;
  EXPECT_LT(still.acc_std_mps2, 0.06);
  const StillnessReport moving =
      detectStillness(buf, sim.imu.front().t_ns + toNanoseconds(3.5), cfg.stillness, cfg.gravity_mps2);
  EXPECT_FALSE(moving.still);
  EXPECT_NE(moving.reason.find("moving"), std::string::npos) << moving.reason;
  const StillnessReport early =
      detectStillness(buf, sim.imu.front().t_ns + toNanoseconds(0.5), cfg.stillness, cfg.gravity_mps2);
  EXPECT_FALSE(early.enough_data);
  // Gravity alignment: the initial orientation reproduces roll and pitch.
  const JplQuaternion q = gravityAlignedOrientation(still.mean_acc_mps2);
  const Eigen::Vector3d up_I = sim.truth(1.0).R_G_I.transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((q.toRotationMatrix() * Eigen::Vector3d::UnitZ() - up_I).norm(), 0.01);
}

TEST(MsckfInitialization, StillStartInitializesAndTracks) {
  test::SimConfig sc;
  sc.duration_s = 15.0;
  sc.still_s = 2.0;
  sc.ramp_s = 2.0;
  const InitRun r = runStatic(sc);
  std::printf("init at %.2f s, max position error %.4f m, %s\n", r.init_t_s, r.max_pos_err_m, r.status.message.c_str());
  ASSERT_TRUE(r.initialized);
  EXPECT_GE(r.init_t_s, 0.9);  // needs a (nearly) full still window
  EXPECT_LE(r.init_t_s, 1.2);
  EXPECT_LT(r.max_pos_err_m, 0.08);
  EXPECT_EQ(r.status.divergences, 0);
}

TEST(MsckfInitialization, MovingStartWaitsAndSaysSo) {
  test::SimConfig sc;
  sc.duration_s = 6.0;
  sc.still_s = 0.0;
  sc.ramp_s = 0.3;
  sc.landmarks = 300;
  const InitRun r = runStatic(sc);
  EXPECT_FALSE(r.initialized);
  EXPECT_FALSE(r.status.initialized);
  EXPECT_NE(r.status.message.find("waiting for a still window"), std::string::npos) << r.status.message;
}

TEST(MsckfInitialization, GentleTakeOffAfterStillStartDoesNotBlock) {
  // Still for 0.6 s only, then a very smooth 4 s ramp: no jerk, and the still
  // window overlaps the start of the motion.
  test::SimConfig sc;
  sc.duration_s = 10.0;
  sc.still_s = 0.6;
  sc.ramp_s = 4.0;
  const InitRun r = runStatic(sc);
  std::printf("gentle take-off: init at %.2f s, max position error %.4f m\n", r.init_t_s, r.max_pos_err_m);
  ASSERT_TRUE(r.initialized) << r.status.message;
  EXPECT_LT(r.init_t_s, 2.0);
  EXPECT_LT(r.max_pos_err_m, 0.08);
}

TEST(MsckfInitialization, UsesTheBiasCorrectorEstimate) {
  test::SimConfig sc;
  sc.duration_s = 8.0;
  sc.still_s = 2.0;
  sc.b_g = Eigen::Vector3d(0.01, -0.02, 0.015);
  GyroBiasEstimate b;
  b.bias_radps = sc.b_g + Eigen::Vector3d(1e-4, -1e-4, 5e-5);
  b.covariance_radps2 = Eigen::Matrix3d::Identity() * 1e-8;
  b.valid = true;
  for (const GyroBiasFusion mode : {GyroBiasFusion::kInitial, GyroBiasFusion::kContinuous}) {
    MsckfConfig cfg;
    cfg.gyro_bias_fusion = mode;
    const InitRun r = runStatic(sc, cfg, b, 20.0);
    ASSERT_TRUE(r.initialized);
    EXPECT_NE(r.status.message.find("corrector"), std::string::npos) << r.status.message;
    EXPECT_LT(r.max_pos_err_m, 0.08);
  }
}

TEST(MsckfInitialization, GyroBiasFusionModes) {
  // A large gyro bias (0.03 rad/s) and a short still window: the still-window
  // mean is a poorer bias than the corrector's (truth + 2e-4, sigma 3e-4).
  test::SimConfig sc;
  sc.duration_s = 12.0;
  sc.still_s = 1.2;
  sc.b_g = Eigen::Vector3d(0.03, -0.02, 0.025);
  GyroBiasEstimate b;
  b.bias_radps = sc.b_g + Eigen::Vector3d(2e-4, -2e-4, 1e-4);
  b.covariance_radps2 = Eigen::Matrix3d::Identity() * 9e-8;
  b.valid = true;
  for (const GyroBiasFusion mode : {GyroBiasFusion::kOff, GyroBiasFusion::kInitial, GyroBiasFusion::kContinuous}) {
    MsckfConfig cfg;
    cfg.gyro_bias_fusion = mode;
    const InitRun r = runStatic(sc, cfg, b, 20.0);
    std::printf("gyro_bias_fusion %-10s: max position error %.4f m\n", toString(mode).c_str(), r.max_pos_err_m);
    ASSERT_TRUE(r.initialized);
    EXPECT_EQ(r.status.divergences, 0);
    EXPECT_LT(r.max_pos_err_m, 0.1);
  }
}

TEST(MsckfInitialization, ConfigFromYaml) {
  const MsckfConfig c = MsckfConfig::fromYaml(
      ConfigNode::parse("max_clones: 12\ngyro_bias_fusion: continuous\nobservability_constraint: false\n"));
  EXPECT_EQ(c.max_clones, 12);
  EXPECT_EQ(c.gyro_bias_fusion, GyroBiasFusion::kContinuous);
  EXPECT_FALSE(c.observability_constraint);
  EXPECT_THROW(MsckfConfig::fromYaml(ConfigNode::parse("max_clone: 12\n")), ConfigError);
  EXPECT_THROW(MsckfConfig::fromYaml(ConfigNode::parse("gyro_bias_fusion: sometimes\n")), ConfigError);
  EXPECT_THROW(MsckfConfig::fromYaml(ConfigNode::parse("max_clones: 1\n")), ConfigError);
  const MsckfConfig f = MsckfConfig::fromYamlFile(std::string(LMSCKF_SOURCE_DIR) + "/launch_cfg/params/msckf.yaml");
  EXPECT_EQ(f.max_clones, MsckfConfig().max_clones);
  EXPECT_DOUBLE_EQ(f.stillness.max_acc_std_mps2, MsckfConfig().stillness.max_acc_std_mps2);
  EXPECT_DOUBLE_EQ(f.stillness.block_s, MsckfConfig().stillness.block_s);
  // The still detector's keys moved into its sub-map; the old flat ones say where.
  try {
    MsckfConfig::fromYaml(ConfigNode::parse("still_window_s: 1.0\n"));
    FAIL() << "a flat still_ key must be an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stillness: {window_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lmsckf::msckf

// The one stillness detector (common/stillness.h): block-mean spreads, the optional tests, its YAML sub-map.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/stillness.h"
#include "synth/random.h"

namespace lmsckf {
namespace {

constexpr double kG = 9.81;

/// 200 Hz samples over [0, duration_s): gravity along +x (EuRoC's IMU x axis is vertical), white noise, optional
/// vibration (a 40 Hz sine, zero-mean within 0.1 s blocks) and a constant rotation rate about z.
ImuBuffer makeImu(double duration_s, double noise, double vibration_mps2, double rate_radps, double tilt_rate_radps) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  const auto draw = [&] { return n01(rng); };
  ImuBuffer buf;
  for (int i = 0; i * 0.005 < duration_s; ++i) {
    const double t = i * 0.005;
    ImuSample s;
    s.t_ns = toNanoseconds(t);
    const double tilt = tilt_rate_radps * t;  // slow rotation about y: the gravity direction moves
    s.acc_mps2 = kG * Eigen::Vector3d(std::cos(tilt), 0.0, std::sin(tilt));
    s.acc_mps2 += synth::drawVector3(draw) * noise;
    s.acc_mps2.y() += vibration_mps2 * std::sin(2.0 * M_PI * 40.0 * t);
    s.gyro_radps = Eigen::Vector3d(0.0, tilt_rate_radps, rate_radps) + synth::drawVector3(draw) * 0.002;
    buf.add(s);
  }
  return buf;
}

TEST(Stillness, VibrationAveragesOutInBlocksButNotInRawSamples) {
  const ImuBuffer imu = makeImu(2.0, 0.01, 1.0, 0.0, 0.0);
  const StillnessConfig blocks;  // the backend's defaults: 0.1 s blocks, 0.15 m/s^2
  const StillnessReport r = detectStillness(imu, imu.back().t_ns, blocks, kG);
  ASSERT_TRUE(r.enough_data);
  EXPECT_TRUE(r.still) << r.reason;
  EXPECT_LT(r.acc_std_mps2, 0.05);
  EXPECT_EQ(r.samples, 200);
  EXPECT_NEAR(r.mean_acc_mps2.x(), kG, 0.01);
  StillnessConfig raw = blocks;
  raw.block_s = 0.0;
  const StillnessReport q = detectStillness(imu, imu.back().t_ns, raw, kG);
  EXPECT_FALSE(q.still);
  EXPECT_NEAR(q.acc_axis_std_mps2.y(), 1.0 / std::sqrt(2.0), 0.02);  // the sine's RMS
  EXPECT_NEAR(q.acc_std_mps2, q.acc_axis_std_mps2.norm(), 1e-12);
  EXPECT_NE(q.reason.find("moving: acc std"), std::string::npos) << q.reason;
}

TEST(Stillness, EachTestSaysWhyAndCanBeSwitchedOff) {
  const ImuBuffer turning = makeImu(2.0, 0.01, 0.0, 0.3, 0.0);
  StillnessConfig c;
  StillnessReport r = detectStillness(turning, turning.back().t_ns, c, kG);
  EXPECT_FALSE(r.still);
  EXPECT_NE(r.reason.find("rotating: mean gyro"), std::string::npos) << r.reason;
  c.max_gyro_mean_radps = 0.0;  // off: a steady turn has no scatter
  r = detectStillness(turning, turning.back().t_ns, c, kG);
  EXPECT_TRUE(r.still) << r.reason;

  StillnessConfig heavy;
  r = detectStillness(turning, turning.back().t_ns, heavy, kG + 1.0);
  EXPECT_NE(r.reason.find("accelerating"), std::string::npos) << r.reason;

  const ImuBuffer tilting = makeImu(2.0, 0.01, 0.0, 0.0, 0.02);  // 0.02 rad/s: 0.01 rad between 0.5 s halves
  StillnessConfig t;
  t.max_tilt_change_rad = 0.004;
  r = detectStillness(tilting, tilting.back().t_ns, t, kG);
  EXPECT_NEAR(r.tilt_change_rad, 0.02 * 0.5, 0.002);
  EXPECT_NE(r.reason.find("tilting"), std::string::npos) << r.reason;
  t.max_tilt_change_rad = 0.0;
  EXPECT_TRUE(detectStillness(tilting, tilting.back().t_ns, t, kG).still);
}

TEST(Stillness, WaitsForAWholeWindow) {
  const ImuBuffer imu = makeImu(2.0, 0.01, 0.0, 0.0, 0.0);
  const StillnessConfig c;
  const StillnessReport early = detectStillness(imu, toNanoseconds(0.5), c, kG);
  EXPECT_FALSE(early.enough_data);
  EXPECT_FALSE(early.still);
  EXPECT_NE(early.reason.find("waiting for 1 s"), std::string::npos) << early.reason;
  EXPECT_FALSE(detectStillness(ImuBuffer(), 0, c, kG).enough_data);
  // Only samples in (t_end - window, t_end] count.
  EXPECT_EQ(detectStillness(imu, toNanoseconds(1.5), c, kG).samples, 200);
}

TEST(Stillness, SubMapOverTheCallersDefaultsWithKeyNamingErrors) {
  const StillnessConfig defaults{0.5, 0.0, 2.6, 0.21, 0.0, 0.0, 0.004};
  const StillnessConfig c = StillnessConfig::fromYaml(ConfigNode::parse("window_s: 0.8\n"), defaults);
  EXPECT_DOUBLE_EQ(c.window_s, 0.8);
  EXPECT_DOUBLE_EQ(c.max_tilt_change_rad, 0.004);
  EXPECT_DOUBLE_EQ(c.block_s, 0.0);
  try {
    StillnessConfig::fromYaml(ConfigNode::parse("max_gyro_std: 0.1\n", "x.yaml"), defaults);
    FAIL() << "a misspelt key must be an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_gyro_std"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StillnessConfig::fromYaml(ConfigNode::parse("block_s: 0.4\n"), defaults), ConfigError);
  EXPECT_THROW(StillnessConfig::fromYaml(ConfigNode::parse("max_acc_std_mps2: -1\n"), defaults), ConfigError);
}

}  // namespace
}  // namespace lmsckf

// Held still first (issue 16's reference clip): at rest at the window start's pose, a smooth speed-up, then the
// trajectory's own motion and light, equal to a clip that starts in flight at start + ramp / 2.
#include <gtest/gtest.h>

#include <cmath>

#include "common/config.h"
#include "common/error.h"
#include "common/math.h"
#include "synth/generator.h"
#include "synth/hold_still.h"
#include "synth/synth_config.h"

namespace lmsckf::synth {
namespace {

TEST(HoldStill, PathTimeRestsThenSpeedsUpSmoothlyToFullPace) {
  const HoldStill h{2.0, 1.0};
  EXPECT_EQ(h.pathTime(-0.5), 0.0);
  EXPECT_EQ(h.pathTime(1.999), 0.0);
  EXPECT_DOUBLE_EQ(h.pathTime(3.0), 0.5);
  EXPECT_DOUBLE_EQ(h.pathTime(7.25), 4.75);
  const double d = 1e-6;
  for (double u : {2.0, 2.25, 2.5, 2.75, 3.0}) {
    const double pace = (h.pathTime(u + d) - h.pathTime(u - d)) / (2 * d);
    EXPECT_NEAR(pace, 0.5 * (1.0 - std::cos(M_PI * (u - 2.0))), 1e-6) << "u " << u;
  }
}

SynthConfig clipConfig() {
  SynthConfig c;
  c.builtin = "figure8";
  c.difficulty = "medium";
  c.seed = 3;
  c.imu.noise = false;
  c.imu.biases = false;
  return c;
}

TEST(HoldStill, HeldClipRestsThenFollowsTheInFlightClipsMotionAndLight) {
  SynthConfig held = clipConfig();
  held.start_s = 4.0;
  held.duration_s = 9.0;
  held.hold = HoldStill{2.0, 1.0};
  SynthConfig flying = clipConfig();
  flying.start_s = 4.5;  // start + ramp / 2
  flying.duration_s = 6.0;
  const SyntheticWorld a(held), b(flying);

  // At rest: no rotation, specific force = -gravity in the IMU frame (norm 9.81), up to two knots (0.2 s)
  // before the ramp, where the cubic spline starts to bend; the least-squares fit lets the ramp ring back by ~1e-6
  // before that: far below any IMU's noise (0.03 m/s^2 a sample).
  const auto& imu = a.imuSamples();
  for (size_t k = 0; k < 360; ++k) {
    ASSERT_LT(imu[k].imu.gyro_radps.norm(), 1e-4) << "sample " << k;
    ASSERT_NEAR(imu[k].imu.acc_mps2.norm(), kGravityW.norm(), 1e-4) << "sample " << k;
  }
  // In flight during the ramp.
  EXPECT_GT(imu[560].imu.gyro_radps.norm(), 1e-2);
  // After the join (3 s): the same poses, IMU and light as the in-flight clip, 3 s later.
  double max_p = 0.0, max_gyro = 0.0, max_acc = 0.0;
  for (size_t k = 0; k + 600 < imu.size() && k < b.imuSamples().size(); ++k) {
    const double ta = a.toSeconds(a.imuStamps()[k + 600]), tb = b.toSeconds(b.imuStamps()[k]);
    max_p = std::max(max_p, (a.trajectory().evaluate(ta).p_W_B - b.trajectory().evaluate(tb).p_W_B).norm());
    max_gyro = std::max(max_gyro, (imu[k + 600].imu.gyro_radps - b.imuSamples()[k].imu.gyro_radps).norm());
    max_acc = std::max(max_acc, (imu[k + 600].imu.acc_mps2 - b.imuSamples()[k].imu.acc_mps2).norm());
  }
  EXPECT_LT(max_p, 1e-3);
  EXPECT_LT(max_gyro, 5e-3);
  EXPECT_LT(max_acc, 5e-2);
  double max_light = 0.0;
  for (size_t k = 0; k + 60 < a.frameStamps().size() && k < b.frameStamps().size(); ++k)
    max_light = std::max(max_light, std::abs(a.illumination(k + 60) - b.illumination(k)));
  EXPECT_LT(max_light, 1e-9);
  EXPECT_FALSE(b.light().episodes().empty());
  // The same exposure calibration, room and objects (built around the same motion).
  EXPECT_NEAR(a.radianceScale(), b.radianceScale(), 1e-4 * b.radianceScale());
  EXPECT_LT((a.scene().room().center - b.scene().room().center).norm(), 1e-3);
  EXPECT_LT((a.scene().room().half - b.scene().room().half).norm(), 1e-3);
  ASSERT_EQ(a.scene().objects().size(), b.scene().objects().size());
  for (size_t i = 0; i < a.scene().objects().size(); ++i)
    EXPECT_LT((a.scene().objects()[i].center - b.scene().objects()[i].center).norm(), 1e-3) << "object " << i;
}

TEST(HoldStill, KeysAreReadAndADurationShorterThanTheHoldIsRefused) {
  const SynthConfig c = SynthConfig::fromYaml(ConfigNode::parse("hold_still_s: 2.5\nhold_ramp_s: 0.8"));
  EXPECT_DOUBLE_EQ(c.hold.hold_s, 2.5);
  EXPECT_DOUBLE_EQ(c.hold.ramp_s, 0.8);
  SynthConfig bad = clipConfig();
  bad.duration_s = 3.0;
  bad.hold = HoldStill{2.5, 1.0};
  EXPECT_THROW(bad.validate(), ConfigError);
}

}  // namespace
}  // namespace lmsckf::synth

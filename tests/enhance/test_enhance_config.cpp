#include <gtest/gtest.h>

#include "enhance/enhance_config.h"

using namespace lmsckf;
using namespace lmsckf::enhance;

namespace {
std::string configErrorOf(const std::string& yaml) {
  try {
    EnhanceConfig::fromYaml(ConfigNode::parse(yaml, "enhance.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(EnhanceConfig, DefaultsAreThePapers) {
  const EnhanceConfig c = EnhanceConfig::fromYaml(ConfigNode());
  EXPECT_EQ(c.mode, Mode::kAuto);
  EXPECT_DOUBLE_EQ(c.homomorphic.r_h, 1.6);
  EXPECT_DOUBLE_EQ(c.homomorphic.r_l, 0.3);
  EXPECT_DOUBLE_EQ(c.homomorphic.c, 1.5);
  EXPECT_DOUBLE_EQ(c.clahe.clip_limit, 4.0);
  EXPECT_DOUBLE_EQ(c.homomorphic.median_target, 32.0);  // not the paper's: the documented 8-bit mapping
  EXPECT_EQ(c.clahe.tiles_x, 8);
  EXPECT_EQ(c.clahe.tiles_y, 8);
}

TEST(EnhanceConfig, ReadsEveryKey) {
  const EnhanceConfig c = EnhanceConfig::fromYaml(ConfigNode::parse(
      "mode: fast\nhomomorphic: {r_h: 1.8, r_l: 0.4, c: 1.2, d0: 20, stretch_low_pct: 1, stretch_high_pct: 99,"
      " median_target: 80, fast_downsample: 4}\nclahe: {clip_limit: 3, tiles_x: 4, tiles_y: 6}\n"
      "auto: {dark_enter_mean: 40, dark_leave_mean: 60, sample_step: 2}\n"));
  EXPECT_EQ(c.mode, Mode::kCombined);  // "fast" is the combined fast path
  EXPECT_DOUBLE_EQ(c.homomorphic.r_h, 1.8);
  EXPECT_DOUBLE_EQ(c.homomorphic.d0, 20.0);
  EXPECT_EQ(c.homomorphic.fast_downsample, 4);
  EXPECT_DOUBLE_EQ(c.homomorphic.median_target, 80.0);
  EXPECT_DOUBLE_EQ(c.clahe.clip_limit, 3.0);
  EXPECT_EQ(c.clahe.tiles_y, 6);
  EXPECT_DOUBLE_EQ(c.auto_mode.dark_leave_mean, 60.0);
  EXPECT_EQ(c.auto_mode.sample_step, 2);
}

TEST(EnhanceConfig, ErrorsNameTheKey) {
  EXPECT_NE(configErrorOf("mode: sharpen\n").find("mode"), std::string::npos);
  EXPECT_NE(configErrorOf("homomorphic: {d0: -3}\n").find("homomorphic.d0"), std::string::npos);
  EXPECT_NE(configErrorOf("homomorphic: {rH: 1.6}\n").find("homomorphic.rH"), std::string::npos);
  EXPECT_NE(configErrorOf("clahe: {tiles_x: 0}\n").find("clahe.tiles_x"), std::string::npos);
  EXPECT_NE(configErrorOf("clahe: {clip_limit: abc}\n").find("clahe.clip_limit"), std::string::npos);
  EXPECT_NE(configErrorOf("auto: {dark_enter_mean: 80, dark_leave_mean: 60}\n").find("auto.dark_leave_mean"),
            std::string::npos);
  EXPECT_NE(configErrorOf("homomorphic: {stretch_low_pct: 50, stretch_high_pct: 40}\n").find("stretch_high_pct"),
            std::string::npos);
  EXPECT_NE(configErrorOf("homomorphic: {median_target: 300}\n").find("homomorphic.median_target"), std::string::npos);
  EXPECT_NE(configErrorOf("homomorphic: {median_target: -1}\n").find("homomorphic.median_target"), std::string::npos);
  EXPECT_NE(configErrorOf("colour: true\n").find("colour"), std::string::npos);
  EXPECT_NE(configErrorOf("clahe: 4\n").find("clahe"), std::string::npos);
}

TEST(EnhanceConfig, ModeNamesRoundTrip) {
  for (Mode m : {Mode::kBypass, Mode::kClahe, Mode::kHomomorphic, Mode::kCombined, Mode::kReference, Mode::kAuto,
                 Mode::kNoiseAware})
    EXPECT_EQ(parseMode(toString(m)), m);
  EXPECT_THROW(parseMode("nonsense"), ConfigError);
}

TEST(EnhanceConfig, ReadsAndValidatesTheNoiseAwareKeys) {
  const EnhanceConfig c = EnhanceConfig::fromYaml(ConfigNode::parse(
      "mode: noise_aware\nnoise_aware:\n  noise_step: 2\n  denoise: {target_log_noise: 0.1, min_sigma_px: 0.3, "
      "max_sigma_px: 1.5}\n  clip: {output_noise_target: 6, min_clip: 1.5}\n  decision: {min_snr: 2, "
      "max_output_noise: 20, transition_frames: 3}\n"));
  EXPECT_EQ(c.mode, Mode::kNoiseAware);
  EXPECT_EQ(c.noise_aware.noise_step, 2);
  EXPECT_DOUBLE_EQ(c.noise_aware.denoise.target_log_noise, 0.1);
  EXPECT_DOUBLE_EQ(c.noise_aware.denoise.min_sigma_px, 0.3);
  EXPECT_DOUBLE_EQ(c.noise_aware.denoise.max_sigma_px, 1.5);
  EXPECT_DOUBLE_EQ(c.noise_aware.clip.output_noise_target, 6.0);
  EXPECT_DOUBLE_EQ(c.noise_aware.clip.min_clip, 1.5);
  EXPECT_DOUBLE_EQ(c.noise_aware.decision.min_snr, 2.0);
  EXPECT_DOUBLE_EQ(c.noise_aware.decision.max_output_noise, 20.0);
  EXPECT_EQ(c.noise_aware.decision.transition_frames, 3);
  EXPECT_NE(configErrorOf("noise_aware: {decision: {transition_frames: -1}}\n")
                .find("noise_aware.decision.transition_frames"),
            std::string::npos);

  EXPECT_NE(
      configErrorOf("noise_aware: {denoise: {target_log_noise: 0}}\n").find("noise_aware.denoise.target_log_noise"),
      std::string::npos);
  EXPECT_NE(configErrorOf("noise_aware: {denoise: {min_sigma_px: 2, max_sigma_px: 1}}\n")
                .find("noise_aware.denoise.max_sigma_px"),
            std::string::npos);
  EXPECT_NE(configErrorOf("noise_aware: {clip: {min_clip: 5}}\n").find("noise_aware.clip.min_clip"), std::string::npos);
  EXPECT_NE(configErrorOf("noise_aware: {decision: {min_snr: -1}}\n").find("noise_aware.decision.min_snr"),
            std::string::npos);
  EXPECT_NE(configErrorOf("noise_aware: {decision: {snr: 1}}\n").find("noise_aware.decision.snr"), std::string::npos);
  EXPECT_NE(configErrorOf("noise_aware: {noise_step: 0}\n").find("noise_aware.noise_step"), std::string::npos);

  EnhanceConfig bad;
  bad.noise_aware.clip.min_clip = 8;  // above clahe.clip_limit 4
  try {
    bad.validate("test");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("noise_aware.clip.min_clip"), std::string::npos) << e.what();
  }
}

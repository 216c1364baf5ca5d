#include <gtest/gtest.h>

#include <filesystem>

#include "bias/gyro_bias_config.h"
#include "common/config.h"

using namespace lmsckf;
using namespace lmsckf::bias;

TEST(GyroBiasConfig, ReadsKeysAndRejectsUnknownOrOutOfRange) {
  const auto c = GyroBiasConfig::fromYaml(ConfigNode::parse("mode: paper\ngate_acc_norm_tol_mps2: 0.5\n"));
  EXPECT_EQ(c.mode, FilterMode::kPaper);
  EXPECT_DOUBLE_EQ(c.gate_acc_norm_tol_mps2, 0.5);
  EXPECT_THROW(GyroBiasConfig::fromYaml(ConfigNode::parse("gate_acc_norm_tol: 0.5\n")), ConfigError);
  EXPECT_THROW(GyroBiasConfig::fromYaml(ConfigNode::parse("mode: magic\n")), ConfigError);
  EXPECT_THROW(GyroBiasConfig::fromYaml(ConfigNode::parse("static_window_s: 0.5\n")), ConfigError);
  EXPECT_DOUBLE_EQ(GyroBiasConfig::fromYaml(ConfigNode::parse("stillness: {window_s: 0.7}\n")).stillness.window_s, 0.7);
  EXPECT_THROW(GyroBiasConfig::fromYaml(ConfigNode::parse("max_gap_s: -1\n")), ConfigError);
  EXPECT_THROW(GyroBiasConfig::fromYaml(ConfigNode::parse("acc_sigma_min_mps2: .nan\n")), ConfigError);
}

TEST(GyroBiasConfig, ShippedParameterFileLoadsAndMatchesTheDefaults) {
  const std::string file = std::string(LMSCKF_SOURCE_DIR) + "/launch_cfg/params/gyro_bias.yaml";
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  const ConfigNode root = ConfigNode::loadFile(file);
  const GyroBiasConfig c = GyroBiasConfig::fromYaml(root.child("gyro_bias"));
  root.finish();
  const GyroBiasConfig d;
  EXPECT_EQ(c.mode, d.mode);
  EXPECT_DOUBLE_EQ(c.gate_acc_norm_tol_mps2, d.gate_acc_norm_tol_mps2);
  EXPECT_DOUBLE_EQ(c.stillness.max_tilt_change_rad, d.stillness.max_tilt_change_rad);
  EXPECT_DOUBLE_EQ(c.stillness.window_s, d.stillness.window_s);
  EXPECT_DOUBLE_EQ(c.stillness.max_gyro_std_radps, d.stillness.max_gyro_std_radps);
  EXPECT_DOUBLE_EQ(c.stillness.max_acc_std_mps2, d.stillness.max_acc_std_mps2);
  EXPECT_DOUBLE_EQ(c.stillness.block_s, d.stillness.block_s);
  EXPECT_DOUBLE_EQ(c.gyro_noise_scale, d.gyro_noise_scale);
}

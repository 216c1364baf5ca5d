// MsckfConfig's YAML: the triangulation options are a sub-map, validated with errors that name the key.
#include <gtest/gtest.h>

#include <string>

#include "common/error.h"
#include "msckf/msckf_config.h"

namespace lmsckf::msckf {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    MsckfConfig::fromYaml(ConfigNode::parse(yaml, "test.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(MsckfConfig, TriangulationSubMapIsRead) {
  const MsckfConfig c = MsckfConfig::fromYaml(ConfigNode::parse(
      "triangulation: {max_reproj_px: 2.5, min_parallax: 0.02, min_depth_m: 0.2, max_depth_m: 30, max_iterations: 7}"));
  EXPECT_DOUBLE_EQ(c.triangulation.max_reproj_px, 2.5);
  EXPECT_DOUBLE_EQ(c.triangulation.min_parallax, 0.02);
  EXPECT_DOUBLE_EQ(c.triangulation.min_depth_m, 0.2);
  EXPECT_DOUBLE_EQ(c.triangulation.max_depth_m, 30.0);
  EXPECT_EQ(c.triangulation.max_iterations, 7);
  const MsckfConfig d = MsckfConfig::fromYaml(ConfigNode());
  EXPECT_DOUBLE_EQ(d.triangulation.max_reproj_px, 3.0);
  EXPECT_DOUBLE_EQ(d.triangulation.max_depth_m, 60.0);
}

TEST(MsckfConfig, TriangulationErrorsNameTheKey) {
  EXPECT_EQ(errorOf("triangulation: {max_reproj_px: 0.01}"),
            "test.yaml: triangulation.max_reproj_px: must be in [0.1, 100], got 0.01");
  EXPECT_EQ(errorOf("triangulation: {min_depth_m: 5, max_depth_m: 2}"),
            "test.yaml: triangulation.min_depth_m: must be smaller than max_depth_m");
  EXPECT_EQ(errorOf("triangulation: {max_iteration: 5}"),
            "test.yaml: triangulation.max_iteration: unknown key (misspelt, or not a parameter of this module)");
  EXPECT_EQ(errorOf("triangulation: 3"), "test.yaml: triangulation: must be a map of keys");
  // The flat keys of earlier files say where they went.
  EXPECT_EQ(
      errorOf("triangulation_max_depth_m: 40"),
      "test.yaml: triangulation_max_depth_m: moved to the triangulation sub-map: triangulation: {max_depth_m: ...}");
}

TEST(MsckfConfig, DynamicInitErrorsNameTheKey) {
  EXPECT_EQ(errorOf("dynamic_init: {window_s: 0.01}"),
            "test.yaml: dynamic_init.window_s: must be in [0.2, 5], got 0.01");
  EXPECT_EQ(errorOf("dynamic_init: {enable: true}"),
            "test.yaml: dynamic_init.enable: unknown key (misspelt, or not a parameter of this module)");
}

TEST(MsckfConfig, TimeOffsetSubMapIsReadAndErrorsNameTheKey) {
  const MsckfConfig c =
      MsckfConfig::fromYaml(ConfigNode::parse("time_offset: {enabled: true, initial_s: -0.004, prior_sigma_s: 0.02}"));
  EXPECT_TRUE(c.time_offset.enabled);
  EXPECT_DOUBLE_EQ(c.time_offset.initial_s, -0.004);
  EXPECT_DOUBLE_EQ(c.time_offset.prior_sigma_s, 0.02);
  const MsckfConfig d = MsckfConfig::fromYaml(ConfigNode());
  EXPECT_FALSE(d.time_offset.enabled);
  EXPECT_DOUBLE_EQ(d.time_offset.initial_s, 0.0);
  EXPECT_DOUBLE_EQ(d.time_offset.prior_sigma_s, 0.01);
  const MsckfConfig f = MsckfConfig::fromYamlFile(std::string(LMSCKF_SOURCE_DIR) + "/launch_cfg/params/msckf.yaml");
  EXPECT_EQ(f.time_offset.enabled, d.time_offset.enabled);
  EXPECT_DOUBLE_EQ(f.time_offset.initial_s, d.time_offset.initial_s);
  EXPECT_DOUBLE_EQ(f.time_offset.prior_sigma_s, d.time_offset.prior_sigma_s);
  EXPECT_EQ(errorOf("time_offset: {prior_sigma_s: 0}"),
            "test.yaml: time_offset.prior_sigma_s: must be in [1e-06, 0.5], got 0");
  EXPECT_EQ(errorOf("time_offset: {initial_s: 1}"), "test.yaml: time_offset.initial_s: must be in [-0.5, 0.5], got 1");
  EXPECT_EQ(errorOf("time_offset: {enable: true}"),
            "test.yaml: time_offset.enable: unknown key (misspelt, or not a parameter of this module)");
}

}  // namespace
}  // namespace lmsckf::msckf

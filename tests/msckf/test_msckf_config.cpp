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

}  // namespace
}  // namespace lmsckf::msckf

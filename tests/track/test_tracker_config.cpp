#include <gtest/gtest.h>

#include "common/error.h"
#include "track/tracker_config.h"

using lmsckf::ConfigError;
using lmsckf::ConfigNode;
using lmsckf::track::TrackerConfig;

TEST(TrackerConfig, DefaultsAreValidAndEmptyYamlGivesDefaults) {
  EXPECT_NO_THROW(TrackerConfig{}.validate());
  const TrackerConfig c = TrackerConfig::fromYaml(ConfigNode::parse("{}"));
  EXPECT_EQ(c.grid_rows, TrackerConfig{}.grid_rows);
  EXPECT_EQ(c.max_features, 200);
}

TEST(TrackerConfig, ReadsKeys) {
  const TrackerConfig c = TrackerConfig::fromYaml(
      ConfigNode::parse("grid_rows: 6\nfast_threshold: 25\nforward_backward_check: false\nstereo_epipolar_px: 1.5\n"));
  EXPECT_EQ(c.grid_rows, 6);
  EXPECT_EQ(c.fast_threshold, 25);
  EXPECT_FALSE(c.forward_backward_check);
  EXPECT_DOUBLE_EQ(c.stereo_epipolar_px, 1.5);
  const TrackerConfig z = TrackerConfig::fromYaml(ConfigNode::parse(
      "klt_gain_compensation: false\ntemporal_min_zncc: 0.5\nbirth_min_zncc: 0\nstereo_min_zncc: 0.95\n"));
  EXPECT_FALSE(z.klt_gain_compensation);
  EXPECT_DOUBLE_EQ(z.temporal_min_zncc, 0.5);
  EXPECT_DOUBLE_EQ(z.birth_min_zncc, 0.0);
  EXPECT_DOUBLE_EQ(z.stereo_min_zncc, 0.95);
  const TrackerConfig n = TrackerConfig::fromYaml(
      ConfigNode::parse("zncc_noise_aware: false\nzncc_noise_min_factor: 0.6\nnew_min_signal_share: 0.5\n"
                        "birth_align: false\nbirth_max_drift_px: 0.8\nbirth_align_correct: true\n"
                        "stereo_new_min_zncc: 0.9\n"));
  EXPECT_FALSE(n.zncc_noise_aware);
  EXPECT_DOUBLE_EQ(n.zncc_noise_min_factor, 0.6);
  EXPECT_DOUBLE_EQ(n.new_min_signal_share, 0.5);
  EXPECT_FALSE(n.birth_align);
  EXPECT_DOUBLE_EQ(n.birth_max_drift_px, 0.8);
  EXPECT_TRUE(n.birth_align_correct);
  EXPECT_DOUBLE_EQ(n.stereo_new_min_zncc, 0.9);
  const TrackerConfig l = TrackerConfig::fromYaml(ConfigNode::parse(
      "landmark_check:\n  enabled: false\n  gate_cam0_px: 3.5\n  gate_cam1_px: 2.5\n  min_count: 20\n"));
  EXPECT_FALSE(l.landmark_check.enabled);
  EXPECT_DOUBLE_EQ(l.landmark_check.gate_cam0_px, 3.5);
  EXPECT_DOUBLE_EQ(l.landmark_check.gate_cam1_px, 2.5);
  EXPECT_EQ(l.landmark_check.min_count, 20);
  const TrackerConfig r = TrackerConfig::fromYaml(ConfigNode::parse(
      "ransac:\n  threshold_px: 1.5\n  max_iterations: 50\n  confidence: 0.99\n  static_motion_px: 0.25\n"
      "  seed: 7\n"));
  EXPECT_EQ(r.ransac.seed, 7u);
  EXPECT_EQ(TrackerConfig{}.ransac.seed, 12345u);
  EXPECT_DOUBLE_EQ(r.ransac.threshold_px, 1.5);
  EXPECT_EQ(r.ransac.max_iterations, 50);
  EXPECT_DOUBLE_EQ(r.ransac.confidence, 0.99);
  EXPECT_DOUBLE_EQ(r.ransac.static_motion_px, 0.25);
  const TrackerConfig s = TrackerConfig::fromYaml(ConfigNode::parse(
      "zncc_noise_from_stereo: true\nstereo_search:\n  level: 2\n  min_depth_m: 0.5\n  patch_radius_px: 3\n"
      "  min_zncc: 0.7\n  level0_zncc: false\n"));
  EXPECT_TRUE(s.zncc_noise_from_stereo);
  EXPECT_EQ(s.stereo_search.level, 2);
  EXPECT_DOUBLE_EQ(s.stereo_search.min_depth_m, 0.5);
  EXPECT_EQ(s.stereo_search.patch_radius_px, 3);
  EXPECT_DOUBLE_EQ(s.stereo_search.min_zncc, 0.7);
  EXPECT_FALSE(s.stereo_search.level0_zncc);
}

TEST(TrackerConfig, StereoSearchLevelMustExistInThePyramid) {
  try {
    TrackerConfig::fromYaml(ConfigNode::parse("pyramid_levels: 1\nstereo_search:\n  level: 2\n", "tracker.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stereo_search.level"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("stereo_search:\n  levl: 1\n")), ConfigError);
}

TEST(TrackerConfig, SubMapErrorsNameTheNestedKey) {
  // A misspelt key inside a sub-map, a sub-map given as a scalar, the old flat key.
  for (const char* yaml : {"ransac:\n  treshold_px: 1\n", "landmark_check: true\n", "ransac_threshold_px: 2\n"}) {
    try {
      TrackerConfig::fromYaml(ConfigNode::parse(yaml, "tracker.yaml"));
      FAIL() << "expected ConfigError for " << yaml;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("tracker.yaml"), std::string::npos) << what;
      const std::string key = std::string(yaml).substr(0, std::string(yaml).find(':'));
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  }
}

TEST(TrackerConfig, UnknownKeyIsAnErrorNamingIt) {
  try {
    TrackerConfig::fromYaml(ConfigNode::parse("grid_rowz: 3\n", "tracker.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("grid_rowz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tracker.yaml"), std::string::npos) << e.what();
  }
}

TEST(TrackerConfig, RejectsOutOfRangeAndInconsistentValues) {
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("fast_threshold: 0\n")), ConfigError);
  EXPECT_EQ(TrackerConfig::fromYaml(ConfigNode::parse("klt_window_px: 14\n")).klt_window_px, 14);  // KLT: even is fine
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("klt_coarse_epsilon: 0\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("patch_window_px: 14\n")), ConfigError);  // even
  EXPECT_EQ(TrackerConfig::fromYaml(ConfigNode::parse("patch_window_px: 9\n")).patch_window_px, 9);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("fast_noise_factor: 4\nfast_threshold_min: 20\n")),
               ConfigError);  // floor above fast_threshold
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("grid_min_per_cell: 9\ngrid_max_per_cell: 4\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("ransac:\n  confidence: 1.5\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("stereo_epipolar_px: -1\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("pyramid_levels: abc\n")), ConfigError);
  EXPECT_EQ(TrackerConfig::fromYaml(ConfigNode::parse("klt_temporal_levels: 2\n")).klt_temporal_levels, 2);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("klt_temporal_levels: -1\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("stereo_min_zncc: 1.5\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("birth_min_zncc: -0.1\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("stereo_new_min_zncc: 1.1\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("zncc_noise_min_factor: -0.5\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("new_min_signal_share: 2\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("birth_max_drift_px: 0\n")), ConfigError);
  EXPECT_THROW(TrackerConfig::fromYaml(ConfigNode::parse("landmark_check:\n  gate_cam1_px: 0\n")), ConfigError);
  try {
    TrackerConfig::fromYaml(ConfigNode::parse("landmark_check:\n  min_count: 2\n", "tracker.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("landmark_check.min_count"), std::string::npos) << e.what();
  }
  TrackerConfig m;
  m.landmark_check.min_count = 2;
  try {
    m.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("landmark_check.min_count"), std::string::npos) << e.what();
  }
  TrackerConfig c;
  c.klt_window_px = 4;
  EXPECT_THROW(c.validate(), ConfigError);
  TrackerConfig z;
  z.temporal_min_zncc = 2.0;
  EXPECT_THROW(z.validate(), ConfigError);
}

TEST(TrackerConfig, ShippedParameterFileLoads) {
  const std::string file = std::string(LMSCKF_SOURCE_DIR) + "/launch_cfg/params/tracker.yaml";
  const TrackerConfig c = TrackerConfig::fromYaml(ConfigNode::loadFile(file));
  EXPECT_EQ(c.max_features, TrackerConfig{}.max_features);
}

#include "track/tracker_config.h"

#include "common/error.h"

namespace lmsckf::track {

RansacConfig RansacConfig::fromYaml(const ConfigNode& n) {
  RansacConfig c;
  n.readInRange("threshold_px", c.threshold_px, 0.01, 100.0);
  n.readInRange("max_iterations", c.max_iterations, 1, 100000);
  n.readInRange("confidence", c.confidence, 0.5, 0.999999);
  n.readInRange("static_motion_px", c.static_motion_px, 0.0, 100.0);
  n.readInRange("seed", c.seed, 0u, 0xffffffffu);
  n.finish();
  return c;
}

LandmarkCheckConfig LandmarkCheckConfig::fromYaml(const ConfigNode& n) {
  LandmarkCheckConfig c;
  n.read("enabled", c.enabled);
  n.readInRange("gate_cam0_px", c.gate_cam0_px, 0.1, 1000.0);
  n.readInRange("gate_cam1_px", c.gate_cam1_px, 0.1, 1000.0);
  n.readInRange("min_count", c.min_count, 3, 100000);
  n.finish();
  return c;
}

StereoSearchConfig StereoSearchConfig::fromYaml(const ConfigNode& n) {
  StereoSearchConfig c;
  n.readInRange("level", c.level, 0, 8);
  n.readInRange("min_depth_m", c.min_depth_m, 0.01, 1e3);
  n.readInRange("patch_radius_px", c.patch_radius_px, 1, 50);
  n.readInRange("min_zncc", c.min_zncc, 0.0, 1.0);
  n.read("level0_zncc", c.level0_zncc);
  n.finish();
  return c;
}

TrackerConfig TrackerConfig::fromYaml(const ConfigNode& n) {
  TrackerConfig c;
  n.readInRange("grid_rows", c.grid_rows, 1, 64);
  n.readInRange("grid_cols", c.grid_cols, 1, 64);
  n.readInRange("grid_min_per_cell", c.grid_min_per_cell, 0, 1000);
  n.readInRange("grid_max_per_cell", c.grid_max_per_cell, 1, 1000);
  n.readInRange("max_features", c.max_features, 1, 100000);
  n.readInRange("fast_threshold", c.fast_threshold, 1, 254);
  n.readInRange("fast_noise_factor", c.fast_noise_factor, 0.0, 100.0);
  n.readInRange("fast_threshold_min", c.fast_threshold_min, 1, 254);
  n.readInRange("fast_retry_noise_factor", c.fast_retry_noise_factor, 0.0, 100.0);
  n.readInRange("min_distance_px", c.min_distance_px, 0.0, 500.0);
  n.readInRange("detect_border_px", c.detect_border_px, 3, 200);
  n.readInRange("detect_block_frames", c.detect_block_frames, 0, 1000);
  n.readInRange("klt_window_px", c.klt_window_px, 5, 101);
  n.readInRange("patch_window_px", c.patch_window_px, 5, 101);
  n.readInRange("pyramid_levels", c.pyramid_levels, 0, 8);
  n.readInRange("klt_temporal_levels", c.klt_temporal_levels, 0, 8);
  n.readInRange("klt_max_iterations", c.klt_max_iterations, 1, 1000);
  n.readInRange("klt_epsilon", c.klt_epsilon, 1e-6, 1.0);
  n.readInRange("klt_coarse_epsilon", c.klt_coarse_epsilon, 1e-6, 1.0);
  n.readInRange("klt_min_eig", c.klt_min_eig, 0.0, 1.0);
  n.read("forward_backward_check", c.forward_backward_check);
  n.readInRange("forward_backward_px", c.forward_backward_px, 0.01, 100.0);
  n.readInRange("track_border_px", c.track_border_px, 0, 200);
  n.read("klt_gain_compensation", c.klt_gain_compensation);
  n.readInRange("temporal_min_zncc", c.temporal_min_zncc, 0.0, 1.0);
  n.readInRange("birth_min_zncc", c.birth_min_zncc, 0.0, 1.0);
  n.read("zncc_noise_aware", c.zncc_noise_aware);
  n.read("zncc_noise_from_stereo", c.zncc_noise_from_stereo);
  n.readInRange("new_min_signal_share", c.new_min_signal_share, 0.0, 1.0);
  n.read("birth_align", c.birth_align);
  n.readInRange("birth_max_drift_px", c.birth_max_drift_px, 0.01, 100.0);
  n.read("birth_align_correct", c.birth_align_correct);
  n.readInRange("zncc_noise_min_factor", c.zncc_noise_min_factor, 0.0, 1.0);
  n.readInRange("stereo_epipolar_px", c.stereo_epipolar_px, 0.01, 100.0);
  n.readInRange("stereo_default_depth_m", c.stereo_default_depth_m, 0.0, 1e4);
  n.readInRange("stereo_ambiguity_depth_m", c.stereo_ambiguity_depth_m, 0.0, 1e4);
  n.readInRange("stereo_min_depth_m", c.stereo_min_depth_m, 0.0, 1e3);
  n.readInRange("stereo_min_zncc", c.stereo_min_zncc, 0.0, 1.0);
  n.readInRange("stereo_new_min_zncc", c.stereo_new_min_zncc, 0.0, 1.0);
  n.readInRange("stereo_new_lr_check_px", c.stereo_new_lr_check_px, 0.0, 100.0);
  n.readInRange("stereo_new_min_gradient_zncc", c.stereo_new_min_gradient_zncc, 0.0, 1.0);
  n.read("require_stereo_for_new", c.require_stereo_for_new);
  c.stereo_search = StereoSearchConfig::fromYaml(n.child("stereo_search"));
  c.landmark_check = LandmarkCheckConfig::fromYaml(n.child("landmark_check"));
  c.ransac = RansacConfig::fromYaml(n.child("ransac"));
  n.readInRange("imu_max_gap_s", c.imu_max_gap_s, 1e-4, 10.0);
  n.readInRange("imu_buffer_size", c.imu_buffer_size, 10, 10000000);
  n.readInRange("max_track_age", c.max_track_age, 0, 1000000);
  n.finish();
  c.validate(n.source());
  return c;
}

void TrackerConfig::validate(const std::string& source) const {
  auto bad = [&](const std::string& what) { throw ConfigError(source + ": " + what); };
  if (grid_rows < 1 || grid_cols < 1) bad("grid_rows and grid_cols must be >= 1");
  if (grid_max_per_cell < 1) bad("grid_max_per_cell must be >= 1");
  if (grid_min_per_cell > grid_max_per_cell)
    bad("grid_min_per_cell (" + std::to_string(grid_min_per_cell) + ") must not exceed grid_max_per_cell (" +
        std::to_string(grid_max_per_cell) + ")");
  if (klt_window_px < 5) bad("klt_window_px must be >= 5");
  if (patch_window_px < 5 || patch_window_px % 2 == 0) bad("patch_window_px must be odd and >= 5");
  if (pyramid_levels < 0 || pyramid_levels > 8) bad("pyramid_levels must be in [0, 8]");
  if (!(klt_epsilon > 0.0) || !(klt_coarse_epsilon > 0.0)) bad("klt_epsilon and klt_coarse_epsilon must be positive");
  if (max_features < 1) bad("max_features must be >= 1");
  if (fast_threshold < 1 || fast_threshold > 254) bad("fast_threshold must be in [1, 254]");
  if (!(fast_noise_factor >= 0.0)) bad("fast_noise_factor must be >= 0");
  if (fast_noise_factor > 0.0 && !(fast_threshold_min >= 1 && fast_threshold_min <= fast_threshold))
    bad("fast_threshold_min must be in [1, fast_threshold]");
  if (detect_border_px < 3) bad("detect_border_px must be >= 3 (FAST needs a 3 px ring)");
  if (!(stereo_epipolar_px > 0.0) || !(ransac.threshold_px > 0.0) || !(forward_backward_px > 0.0))
    bad("thresholds must be positive");
  if (!(ransac.confidence > 0.0 && ransac.confidence < 1.0)) bad("ransac.confidence must be in (0, 1)");
  if (ransac.max_iterations < 1) bad("ransac.max_iterations must be >= 1");
  if (!(imu_max_gap_s > 0.0)) bad("imu_max_gap_s must be positive");
  for (const double z : {temporal_min_zncc, birth_min_zncc, stereo_min_zncc, stereo_new_min_zncc})
    if (!(z >= 0.0 && z <= 1.0))
      bad("temporal_min_zncc, birth_min_zncc, stereo_min_zncc and stereo_new_min_zncc must be in [0, 1]");
  if (!(new_min_signal_share >= 0.0 && new_min_signal_share <= 1.0)) bad("new_min_signal_share must be in [0, 1]");
  if (!(birth_max_drift_px > 0.0)) bad("birth_max_drift_px must be positive");
  if (!(zncc_noise_min_factor >= 0.0 && zncc_noise_min_factor <= 1.0)) bad("zncc_noise_min_factor must be in [0, 1]");
  if (!(landmark_check.gate_cam0_px > 0.0) || !(landmark_check.gate_cam1_px > 0.0))
    bad("landmark_check.gate_cam0_px and landmark_check.gate_cam1_px must be positive");
  if (landmark_check.min_count < 3) bad("landmark_check.min_count must be >= 3 (a pose needs three points)");
  if (stereo_search.level > pyramid_levels)
    bad("stereo_search.level (" + std::to_string(stereo_search.level) + ") must not exceed pyramid_levels (" +
        std::to_string(pyramid_levels) + ")");
  if (!(stereo_search.min_depth_m > 0.0)) bad("stereo_search.min_depth_m must be positive");
  if (stereo_search.patch_radius_px < 1) bad("stereo_search.patch_radius_px must be >= 1");
  if (imu_buffer_size < 10) bad("imu_buffer_size must be >= 10");
}

}  // namespace lmsckf::track

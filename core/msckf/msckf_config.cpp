#include "msckf/msckf_config.h"

namespace lmsckf::msckf {

std::string toString(GyroBiasFusion mode) {
  switch (mode) {
    case GyroBiasFusion::kOff:
      return "off";
    case GyroBiasFusion::kInitial:
      return "initial";
    case GyroBiasFusion::kContinuous:
      return "continuous";
  }
  return "off";
}

TriangulationConfig TriangulationConfig::fromYaml(const ConfigNode& n) {
  TriangulationConfig c;
  n.readInRange("max_reproj_px", c.max_reproj_px, 0.1, 100.0);
  n.readInRange("min_parallax", c.min_parallax, 0.0, 1.0);
  n.readInRange("min_depth_m", c.min_depth_m, 0.01, 10.0);
  n.readInRange("max_depth_m", c.max_depth_m, 1.0, 1e4);
  n.readInRange("max_iterations", c.max_iterations, 1, 100);
  if (c.min_depth_m >= c.max_depth_m) n.fail("min_depth_m", "must be smaller than max_depth_m");
  n.finish();
  return c;
}

DynamicInitConfig DynamicInitConfig::fromYaml(const ConfigNode& n) {
  DynamicInitConfig c;
  n.read("enabled", c.enabled);
  n.readInRange("window_s", c.window_s, 0.2, 5.0);
  n.readInRange("min_frames", c.min_frames, 3, 1000);
  n.readInRange("min_features", c.min_features, 3, 10000);
  n.readInRange("min_observations", c.min_observations, 2, 1000);
  n.readInRange("max_depth_m", c.max_depth_m, 0.5, 1e3);
  n.readInRange("max_iterations", c.max_iterations, 1, 100);
  n.readInRange("outlier_sigma", c.outlier_sigma, 1.0, 100.0);
  n.readInRange("max_residual_rms", c.max_residual_rms, 0.1, 100.0);
  n.readInRange("max_gravity_error_mps2", c.max_gravity_error_mps2, 0.01, 5.0);
  n.readInRange("max_condition", c.max_condition, 10.0, 1e16);
  n.readInRange("max_tilt_sigma_rad", c.max_tilt_sigma_rad, 1e-5, 1.0);
  n.readInRange("max_velocity_sigma_mps", c.max_velocity_sigma_mps, 1e-4, 10.0);
  n.readInRange("max_gyro_bias_sigma_radps", c.max_gyro_bias_sigma_radps, 1e-6, 1.0);
  n.readInRange("acc_bias_prior_sigma_mps2", c.acc_bias_prior_sigma_mps2, 1e-4, 10.0);
  n.readInRange("max_still_speed_mps", c.max_still_speed_mps, 0.0, 10.0);
  n.readInRange("min_acc_excitation_mps2", c.min_acc_excitation_mps2, 0.0, 10.0);
  n.read("refuse_constant_velocity", c.refuse_constant_velocity);
  n.readInRange("covariance_scale", c.covariance_scale, 1.0, 1e4);
  n.read("replay_window", c.replay_window);
  n.finish();
  return c;
}

TimeOffsetConfig TimeOffsetConfig::fromYaml(const ConfigNode& n) {
  TimeOffsetConfig c;
  n.read("enabled", c.enabled);
  n.readInRange("initial_s", c.initial_s, -0.5, 0.5);
  n.readInRange("prior_sigma_s", c.prior_sigma_s, 1e-6, 0.5);
  n.finish();
  return c;
}

MsckfConfig MsckfConfig::fromYaml(const ConfigNode& n) {
  MsckfConfig c;
  n.readInRange("gravity_mps2", c.gravity_mps2, 9.0, 10.5);
  n.readInRange("gyro_noise_scale", c.gyro_noise_scale, 1e-3, 1e3);
  n.readInRange("gyro_bias_noise_scale", c.gyro_bias_noise_scale, 1e-3, 1e3);
  n.readInRange("acc_noise_scale", c.acc_noise_scale, 1e-3, 1e3);
  n.readInRange("acc_bias_noise_scale", c.acc_bias_noise_scale, 1e-3, 1e3);
  n.readInRange("max_imu_extrapolation_s", c.max_imu_extrapolation_s, 0.0, 1.0);

  n.readInRange("pixel_noise_px", c.pixel_noise_px, 0.01, 20.0);
  n.readInRange("min_track_length", c.min_track_length, 2, 1000);
  // The flat keys of earlier parameter files: say where they went rather than "unknown key".
  for (const char* k : {"max_reproj_px", "min_parallax", "min_depth_m", "max_depth_m", "max_iterations"})
    n.rejectMoved(std::string("triangulation_") + k, "triangulation", k);
  c.triangulation = TriangulationConfig::fromYaml(n.child("triangulation"));
  n.readInRange("chi2_confidence", c.chi2_confidence, 0.5, 0.9999);

  n.readInRange("max_clones", c.max_clones, 4, 200);
  n.readInRange("prune_rotation_rad", c.prune_rotation_rad, 0.0, 3.15);
  n.readInRange("prune_translation_m", c.prune_translation_m, 0.0, 100.0);
  n.readInRange("prune_tracking_rate", c.prune_tracking_rate, 0.0, 1.0);

  n.read("observability_constraint", c.observability_constraint);

  n.read("estimate_extrinsics", c.estimate_extrinsics);
  n.readInRange("extrinsic_rotation_sigma_rad", c.extrinsic_rotation_sigma_rad, 0.0, 1.0);
  n.readInRange("extrinsic_translation_sigma_m", c.extrinsic_translation_sigma_m, 0.0, 1.0);
  c.time_offset = TimeOffsetConfig::fromYaml(n.child("time_offset"));

  for (const char* k : {"window_s", "block_s", "max_acc_std_mps2", "max_gyro_std_radps", "max_gyro_mean_radps",
                        "max_gravity_error_mps2"})
    n.rejectMoved(std::string("still_") + k, "stillness", k);
  c.stillness = StillnessConfig::fromYaml(n.child("stillness"), c.stillness);
  n.readInRange("init_sigma_roll_pitch_rad", c.init_sigma_roll_pitch_rad, 1e-6, 1.0);
  n.readInRange("init_sigma_yaw_rad", c.init_sigma_yaw_rad, 1e-6, 3.2);
  n.readInRange("init_sigma_position_m", c.init_sigma_position_m, 1e-6, 100.0);
  n.readInRange("init_sigma_velocity_mps", c.init_sigma_velocity_mps, 1e-6, 100.0);
  n.readInRange("init_sigma_gyro_bias_radps", c.init_sigma_gyro_bias_radps, 1e-7, 1.0);
  n.readInRange("init_sigma_acc_bias_mps2", c.init_sigma_acc_bias_mps2, 1e-6, 10.0);
  c.dynamic_init = DynamicInitConfig::fromYaml(n.child("dynamic_init"));

  std::string fusion = toString(c.gyro_bias_fusion);
  n.readChoice("gyro_bias_fusion", fusion, {"off", "initial", "continuous"});
  c.gyro_bias_fusion = fusion == "off"       ? GyroBiasFusion::kOff
                       : fusion == "initial" ? GyroBiasFusion::kInitial
                                             : GyroBiasFusion::kContinuous;
  n.readInRange("gyro_bias_cov_scale", c.gyro_bias_cov_scale, 1e-3, 1e6);

  n.read("reset_on_divergence", c.reset_on_divergence);
  n.readInRange("max_velocity_mps", c.max_velocity_mps, 0.1, 1000.0);
  n.readInRange("max_position_sigma_m", c.max_position_sigma_m, 0.01, 1e6);
  n.readInRange("max_velocity_sigma_mps", c.max_velocity_sigma_mps, 0.01, 1e3);
  n.readInRange("max_attitude_sigma_rad", c.max_attitude_sigma_rad, 1e-3, 3.2);
  n.readInRange("nis_window_frames", c.nis_window_frames, 1, 10000);
  n.readInRange("nis_max_reject_ratio", c.nis_max_reject_ratio, 0.0, 1.0);
  n.readInRange("nis_min_features", c.nis_min_features, 1, 10000);
  n.finish();
  return c;
}

}  // namespace lmsckf::msckf

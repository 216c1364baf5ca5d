#include "bias/gyro_bias_config.h"

#include <initializer_list>
#include <utility>

namespace lmsckf::bias {

std::string toString(FilterMode mode) {
  return mode == FilterMode::kPaper ? "paper" : "error_state";
}

GyroBiasConfig GyroBiasConfig::fromYaml(const ConfigNode& n) {
  GyroBiasConfig c;
  std::string mode = toString(c.mode);
  n.readChoice("mode", mode, {"paper", "error_state"});
  c.mode = (mode == "paper") ? FilterMode::kPaper : FilterMode::kErrorState;
  n.readInRange("gravity_mps2", c.gravity_mps2, 9.0, 10.5);
  n.read("normalize_accel", c.normalize_accel);
  n.readInRange("gyro_noise_scale", c.gyro_noise_scale, 0.1, 1e4);
  n.readInRange("bias_walk_scale", c.bias_walk_scale, 0.0, 1e4);
  n.readInRange("acc_sigma_min_mps2", c.acc_sigma_min_mps2, 1e-4, 20.0);
  n.readInRange("lowpass_window_s", c.lowpass_window_s, 0.0, 2.0);
  n.readInRange("gate_acc_norm_tol_mps2", c.gate_acc_norm_tol_mps2, 0.0, 20.0);
  n.readInRange("gate_gyro_max_radps", c.gate_gyro_max_radps, 0.0, 50.0);
  n.readInRange("gate_jerk_max_mps3", c.gate_jerk_max_mps3, 0.0, 1e5);
  n.read("static_update", c.static_update);
  for (const auto& [flat, key] : std::initializer_list<std::pair<const char*, const char*>>{
           {"static_window_s", "window_s"},
           {"static_gyro_std_max_radps", "max_gyro_std_radps"},
           {"static_acc_std_max_mps2", "max_acc_std_mps2"},
           {"static_tilt_change_max_rad", "max_tilt_change_rad"}})
    n.rejectMoved(flat, "stillness", key, "spreads are norms over the axes: per-axis limit times sqrt(3)");
  c.stillness = StillnessConfig::fromYaml(n.child("stillness"), c.stillness);
  n.readInRange("static_rate_nsigma", c.static_rate_nsigma, 0.0, 100.0);
  n.readInRange("static_rate_tol_radps", c.static_rate_tol_radps, 0.0, 10.0);
  n.readInRange("static_min_bias_sigma_radps", c.static_min_bias_sigma_radps, 0.0, 1.0);
  n.readInRange("static_sigma_min_radps", c.static_sigma_min_radps, 1e-6, 1.0);
  n.readInRange("initial_bias_sigma_radps", c.initial_bias_sigma_radps, 1e-6, 10.0);
  n.readInRange("initial_tilt_sigma_rad", c.initial_tilt_sigma_rad, 1e-6, 3.2);
  n.readInRange("valid_sigma_radps", c.valid_sigma_radps, 1e-6, 10.0);
  n.readInRange("converged_sigma_radps", c.converged_sigma_radps, 1e-6, 10.0);
  n.readInRange("max_gap_s", c.max_gap_s, 1e-4, 100.0);
  n.read("marginalize_yaw", c.marginalize_yaw);
  n.read("paper_zero_q3", c.paper_zero_q3);
  n.finish();
  return c;
}

}  // namespace lmsckf::bias

#pragma once
// Parameters of the gyro-bias corrector (complementary Kalman filter of the
// paper's Sec. 3.2, eqs. (8)-(14)). Defaults were measured on the real EuRoC
// V1_01 / V1_02 IMU streams (see docs/bias.md, "Choosing the defaults").
#include <string>

#include "common/config.h"
#include "common/stillness.h"

namespace lmsckf::bias {

/// Which filter form runs.
enum class FilterMode {
  /// The paper's form: 7-state total-state EKF on [q_I_G (4 numbers), b_g],
  /// additive quaternion update, then q3 := 0 and renormalize (eq. (14) text).
  kPaper,
  /// Multiplicative error-state EKF on [dtheta (3), db (3)]; yaw is never
  /// touched by the update and is marginalized out of the covariance.
  kErrorState,
};

/// Every parameter of the corrector (the `gyro_bias:` map of launch_cfg/params/gyro_bias.yaml); copied by the
/// corrector. Rates in rad/s, accelerations in m/s^2, times in s.
struct GyroBiasConfig {
  FilterMode mode = FilterMode::kErrorState;
  double gravity_mps2 = 9.81;
  /// Measurement z = g * a/|a| (true) or the raw accelerometer (false).
  bool normalize_accel = true;

  // ---- noise -------------------------------------------------------------
  /// Multiplies ImuCalibration::gyro_noise_density for propagation. The
  /// datasheet density (1.7e-4 rad/s/sqrt(Hz)) ignores the rotor vibration
  /// that dominates the real EuRoC gyro (per-sample std 0.01-0.1 rad/s).
  double gyro_noise_scale = 20.0;
  /// Multiplies ImuCalibration::gyro_random_walk (1: the datasheet value;
  /// larger values made the real-data estimate noisier, docs/bias.md).
  double bias_walk_scale = 1.0;
  /// Floor of the accelerometer measurement std (per axis, per sample), about
  /// the rotor-vibration std measured in EuRoC flight (~1 m/s^2). The std
  /// actually used is max(floor, mean per-axis accelerometer std over the
  /// detector window), so stronger vibration and motion lower the weight.
  double acc_sigma_min_mps2 = 1.0;

  // ---- gate for the gravity update (on short moving averages) ------------
  double lowpass_window_s = 0.1;        ///< moving average for the gate signals
  double gate_acc_norm_tol_mps2 = 0.3;  ///< | |a_lp| - g | below this
  double gate_gyro_max_radps = 0.5;     ///< |w_lp - b| below this
  double gate_jerk_max_mps3 = 5.0;      ///< |d a_lp / dt| below this

  // ---- zero-rate update at rest ---------------------------------------------
  bool static_update = true;  ///< use gyro = bias when at rest
  /// The rest detector (`stillness:` sub-map, common/stillness.h) on raw samples over 0.5 s: the spreads are
  /// norms over the axes (per-axis limits 0.12 rad/s and 1.5 m/s^2 times sqrt(3): the same verdict for isotropic
  /// noise), loose because rotor vibration passes them; the strongest test that the platform does not rotate while
  /// its rotors vibrate is the tilt between the window's halves (mean accelerometer direction). The same tilt bound
  /// applies to the drift from the direction at the start of a rest phase (RestDetector).
  StillnessConfig stillness{0.5, 0.0, 2.6, 0.21, 0.0, 0.0, 0.004};
  /// The window's mean rate must agree with the current bias estimate:
  /// |mean_i - b_i| < static_rate_nsigma * sqrt(P_ii + std_i^2/N) + static_rate_tol_radps.
  /// This rejects a steady turn about gravity, which the two tests above
  /// cannot see (the accelerometer is blind to it, the gyro std is small).
  double static_rate_nsigma = 4.0;
  double static_rate_tol_radps = 3.0e-3;
  /// Zero-rate updates stop once every bias std is below this: a platform
  /// "at rest" may still turn slowly (a MAV on a soft floor, a smoothed
  /// trajectory), so the zero-rate information is capped and the gravity
  /// update keeps the horizontal components open to correction.
  double static_min_bias_sigma_radps = 5.0e-4;
  /// Floor of the per-sample std of the zero-rate measurement (rad/s).
  double static_sigma_min_radps = 2.4e-3;

  // ---- initialization, validity, robustness --------------------------------
  double initial_bias_sigma_radps = 0.05;
  double initial_tilt_sigma_rad = 0.05;
  /// Estimate is flagged valid when every axis' std is below this.
  double valid_sigma_radps = 2.0e-3;
  /// An axis counts as converged when its std is below this.
  double converged_sigma_radps = 1.0e-3;
  /// A step longer than this is a gap: no propagation across it; the
  /// attitude is re-initialized from the accelerometer.
  double max_gap_s = 0.05;
  /// Error-state mode only: remove the yaw direction from the covariance
  /// after each step (exact marginalization: world yaw is never measured and
  /// does not feed back into tilt). false keeps it (yaw variance grows).
  bool marginalize_yaw = true;
  /// Paper mode only: apply the paper's q3 := 0 after each step (true, the
  /// paper). false is a diagnostic that isolates the effect of that reset.
  bool paper_zero_q3 = true;

  static GyroBiasConfig fromYaml(const ConfigNode& node);
};

/// "paper" or "error_state" (the YAML spelling of `mode`).
std::string toString(FilterMode mode);

}  // namespace lmsckf::bias

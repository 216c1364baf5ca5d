#pragma once
// Parameters of the stereo MSCKF backend. Defaults work on EuRoC (20 Hz
// stereo, 200 Hz ADIS16448 IMU); every key is read from launch_cfg/params/msckf.yaml.
#include <string>

#include "common/config.h"
#include "common/stillness.h"

namespace lmsckf::msckf {

/// How the gyro-bias corrector's estimate (GyroBiasEstimate) enters the filter.
enum class GyroBiasFusion {
  kOff,         ///< ignored
  kInitial,     ///< only the initial b_g (and its covariance) at (re-)initialization
  kContinuous,  ///< initial + a pseudo-measurement z = b_g with the corrector's covariance at every frame
};

/// Triangulation of a finished track (msckf/triangulation.h), the `triangulation:` sub-map of the MSCKF's YAML.
struct TriangulationConfig {
  double max_reproj_px = 3.0;  ///< max reprojection error of a triangulated feature, cam0 pixels
  double min_parallax = 0.01;  ///< max camera-centre distance / depth (stereo counts)
  double min_depth_m = 0.1;
  double max_depth_m = 60.0;
  int max_iterations = 10;  ///< Levenberg-Marquardt iterations

  static TriangulationConfig fromYaml(const ConfigNode& node);
};

/// Dynamic initialization (msckf/dynamic_initializer.h), the `dynamic_init:` sub-map of the MSCKF's YAML.
/// Used only when the still detector has a full window and says "not still": static init stays preferred.
struct DynamicInitConfig {
  bool enabled = false;                 ///< off: behaviour of the static-only backend (waits for a still window)
  double window_s = 1.0;                ///< span of stereo frames (and IMU) the alignment uses
  int min_frames = 12;                  ///< stereo frames in the window
  int min_features = 20;                ///< tracks seen in >= min_observations frames of the window
  int min_observations = 3;             ///< frames a track needs to enter the alignment
  double max_depth_m = 20.0;            ///< stereo points farther than this are not used (depth sigma ~ z^2)
  int max_iterations = 10;              ///< Gauss-Newton iterations of the refinement
  double outlier_sigma = 5.0;           ///< whitened 3-D residual of an observation above this: its track is dropped
  double max_residual_rms = 2.0;        ///< whitened residual RMS per degree of freedom above this: refused
  double max_gravity_error_mps2 = 1.0;  ///< linear solve's | |g| - gravity | above this: refused
  double max_condition = 1e9;           ///< condition number of the Jacobi-scaled information matrix
  double max_tilt_sigma_rad = 0.03;     ///< 1-sigma of the gravity direction
  double max_velocity_sigma_mps = 0.2;
  double max_gyro_bias_sigma_radps = 0.02;
  double acc_bias_prior_sigma_mps2 = 0.1;  ///< prior b_a ~ N(0, sigma^2); flagged when the window does not halve it
  double min_acc_excitation_mps2 = 0.05;   ///< spread of the world-frame acceleration below this: "constant velocity"
  double max_still_speed_mps = 0.05;  ///< still by the IMU but the alignment's speed above this: dynamic, not static
  bool refuse_constant_velocity = false;  ///< true: refuse such a window instead of flagging it
  double covariance_scale = 4.0;          ///< the solution's covariance is inflated by this (time-correlated errors)
  /// true: the filter starts at the window's first frame and runs through the window's frames before its first
  /// output (its tracks and clones then cover the window); false: it starts at the newest frame. A first
  /// start only: a re-initialization in motion starts at the newest frame.
  bool replay_window = true;

  static DynamicInitConfig fromYaml(const ConfigNode& node);
};

/// Online camera-IMU time offset t_d (camera stamp + t_d = IMU time), the `time_offset:` sub-map of the MSCKF's
/// YAML: a 1-D parameter block of the state, estimated as in OpenVINS (docs/msckf.md, "Time offset").
struct TimeOffsetConfig {
  bool enabled = false;         ///< off: the clone of a frame is the IMU pose at its stamp + initial_s
  double initial_s = 0.0;       ///< t_d at every (re-)initialization (a known calibration, else 0), s
  double prior_sigma_s = 0.01;  ///< 1-sigma of that initial value, s

  static TimeOffsetConfig fromYaml(const ConfigNode& node);
};

/// Every parameter of the backend (the `msckf:` map of pipeline.yaml / msckf.yaml), validated on load; the
/// Estimator copies it. Angles in rad, lengths in m, times in s, noise scales multiply the calibration's densities.
struct MsckfConfig {
  // --- World -------------------------------------------------------------
  double gravity_mps2 = 9.81;  ///< g_G = [0, 0, -gravity]

  // --- IMU noise: ImuCalibration's densities times these factors ----------
  double gyro_noise_scale = 1.0;
  double gyro_bias_noise_scale = 1.0;
  double acc_noise_scale = 1.0;
  double acc_bias_noise_scale = 1.0;
  double max_imu_extrapolation_s = 0.05;  ///< frame newer than the last IMU sample by more: rejected

  // --- Camera / features -------------------------------------------------
  double pixel_noise_px = 1.0;        ///< 1-sigma of a normalized-coordinate observation, in cam0 pixels
  int min_track_length = 3;           ///< observations (frames) a track needs to be used
  TriangulationConfig triangulation;  ///< `triangulation:` sub-map
  double chi2_confidence = 0.95;      ///< gating quantile of the chi-squared test

  // --- Sliding window (S-MSCKF pruning) -----------------------------------
  int max_clones = 20;                 ///< window size; 2 clones are pruned when exceeded
  double prune_rotation_rad = 0.2618;  ///< clone is redundant when it rotated less than this ...
  double prune_translation_m = 0.4;    ///< ... and moved less than this from the key clone ...
  double prune_tracking_rate = 0.5;    ///< ... and at least this share of features was tracked

  // --- Observability constraint (S-MSCKF's OC-EKF, Hesch et al. 2014) ----
  bool observability_constraint = true;

  // --- Cam0-IMU extrinsics -----------------------------------------------
  bool estimate_extrinsics = true;  ///< false: fixed at the calibration (zero covariance)
  double extrinsic_rotation_sigma_rad = 0.0175;
  double extrinsic_translation_sigma_m = 0.01;
  TimeOffsetConfig time_offset;  ///< `time_offset:` sub-map

  // --- Static initialization ---------------------------------------------
  /// Still detector of the static initialization and resets (`stillness:` sub-map; block means of 0.1 s
  /// because rotor vibration averages out within a block, real motion does not).
  StillnessConfig stillness;
  double init_sigma_roll_pitch_rad = 0.01;
  double init_sigma_yaw_rad = 1e-3;  ///< yaw defines the world frame: nearly exact by construction
  double init_sigma_position_m = 1e-3;
  double init_sigma_velocity_mps = 0.05;
  double init_sigma_gyro_bias_radps = 0.005;
  double init_sigma_acc_bias_mps2 = 0.05;
  DynamicInitConfig dynamic_init;  ///< `dynamic_init:` sub-map

  // --- Gyro-bias corrector fusion ----------------------------------------
  GyroBiasFusion gyro_bias_fusion = GyroBiasFusion::kInitial;
  double gyro_bias_cov_scale = 1.0;  ///< inflates the corrector's covariance before use

  // --- Health / divergence -----------------------------------------------
  bool reset_on_divergence = true;
  double max_velocity_mps = 20.0;
  double max_position_sigma_m = 50.0;
  double max_velocity_sigma_mps = 5.0;
  double max_attitude_sigma_rad = 0.5;
  int nis_window_frames = 10;         ///< consecutive frames ...
  double nis_max_reject_ratio = 0.8;  ///< ... with more chi2 rejects than this share ...
  int nis_min_features = 8;           ///< ... among at least this many candidates = divergence

  static MsckfConfig fromYaml(const ConfigNode& node);
  static MsckfConfig fromYamlFile(const std::string& file) { return fromYaml(ConfigNode::loadFile(file)); }
};

/// "off", "initial" or "continuous" (the YAML spelling of `gyro_bias_fusion`).
std::string toString(GyroBiasFusion mode);

}  // namespace lmsckf::msckf

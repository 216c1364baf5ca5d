# Stereo MSCKF backend (core/msckf, lmsckf::msckf::MsckfConfig). Defaults for
# EuRoC (20 Hz stereo, 200 Hz ADIS16448). Every key is optional; unknown keys
# are errors. See docs/msckf.md.

gravity_mps2: 9.81

# IMU noise = the calibration's (imu0/sensor.yaml) densities times these factors.
gyro_noise_scale: 1.0
gyro_bias_noise_scale: 1.0
acc_noise_scale: 1.0
acc_bias_noise_scale: 1.0
max_imu_extrapolation_s: 0.05

# Features / measurement model
pixel_noise_px: 1.0            # 1-sigma of an undistorted normalized observation, in cam0 pixels
min_track_length: 3
triangulation:                 # linear start + Levenberg-Marquardt in inverse depth, then checks
  max_reproj_px: 3.0
  min_parallax: 0.01           # max camera-centre distance / depth (stereo baseline counts)
  min_depth_m: 0.1             # must be smaller than max_depth_m
  max_depth_m: 60.0
  max_iterations: 10           # Levenberg-Marquardt iterations
chi2_confidence: 0.95          # upper 95 % quantile gate (not S-MSCKF's 5 % one)

# Sliding window with S-MSCKF pruning (2 clones removed when over max_clones)
max_clones: 20
prune_rotation_rad: 0.2618
prune_translation_m: 0.4
prune_tracking_rate: 0.5

observability_constraint: true  # OC-EKF of S-MSCKF / Hesch et al. 2014

estimate_extrinsics: true       # false: cam0-IMU extrinsics fixed at the calibration
extrinsic_rotation_sigma_rad: 0.0175
extrinsic_translation_sigma_m: 0.01

# Online camera-IMU time offset t_d (camera stamp + t_d = IMU time; docs/msckf.md, "Time offset"): the clone of a
# frame is the IMU pose at stamp + t_d. Off: t_d stays at initial_s.
time_offset:
  enabled: false
  initial_s: 0.0                # at every (re-)initialization
  prior_sigma_s: 0.01

# Static initialization from a detected still window
stillness:                      # the one stillness detector (common/stillness.h)
  window_s: 1.0
  block_s: 0.1                  # spreads of 0.1 s block means: rotor vibration averages out
  max_acc_std_mps2: 0.15
  max_gyro_std_radps: 0.03
  max_gyro_mean_radps: 0.2
  max_gravity_error_mps2: 0.5
  max_tilt_change_rad: 0.0      # off
init_sigma_roll_pitch_rad: 0.01
init_sigma_yaw_rad: 0.001
init_sigma_position_m: 0.001
init_sigma_velocity_mps: 0.05
init_sigma_gyro_bias_radps: 0.005
init_sigma_acc_bias_mps2: 0.05

# Dynamic initialization in motion (stereo + IMU alignment over a short window; docs/msckf.md). Off: the
# backend waits for a still window. Static initialization stays preferred when the platform is still.
dynamic_init:
  enabled: false
  window_s: 1.0
  min_frames: 12
  min_features: 20
  min_observations: 3
  max_depth_m: 20.0
  max_iterations: 10
  outlier_sigma: 5.0
  max_residual_rms: 2.0
  max_gravity_error_mps2: 1.0
  max_condition: 1.0e9
  max_tilt_sigma_rad: 0.03
  max_velocity_sigma_mps: 0.2
  max_gyro_bias_sigma_radps: 0.02
  acc_bias_prior_sigma_mps2: 0.1
  min_acc_excitation_mps2: 0.05
  max_still_speed_mps: 0.05
  refuse_constant_velocity: false
  covariance_scale: 4.0
  replay_window: true   # the filter starts at the window's first frame and runs through its frames (first start)

# Gyro-bias corrector (core/bias) fusion: off | initial | continuous
gyro_bias_fusion: initial
gyro_bias_cov_scale: 1.0        # continuous mode: 1 hurts on the dark twins, 1000 is harmless (docs/msckf.md)

# Health: divergence detection and online reset
reset_on_divergence: true
max_velocity_mps: 20.0
max_position_sigma_m: 50.0
max_velocity_sigma_mps: 5.0
max_attitude_sigma_rad: 0.5
nis_window_frames: 10
nis_max_reject_ratio: 0.8
nis_min_features: 8

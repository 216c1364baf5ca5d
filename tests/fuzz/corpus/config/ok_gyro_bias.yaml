# Gyro-bias corrector (core/bias, docs/bias.md). Values = the GyroBiasConfig
# defaults; measurements behind them are in docs/bias.md.
gyro_bias:
  mode: error_state            # paper | error_state
  gravity_mps2: 9.81
  normalize_accel: true        # z = g * a/|a|
  # noise (multiply imu0/sensor.yaml's densities: rotor vibration dominates)
  gyro_noise_scale: 20.0
  bias_walk_scale: 1.0
  acc_sigma_min_mps2: 1.0      # floor; the window's accelerometer std is used when larger
  # gravity-update gate, on 0.1 s moving averages
  lowpass_window_s: 0.1
  gate_acc_norm_tol_mps2: 0.3
  gate_gyro_max_radps: 0.5
  gate_jerk_max_mps3: 5.0
  # zero-rate (at rest) detector
  static_update: true
  static_window_s: 0.5
  static_gyro_std_max_radps: 0.12
  static_acc_std_max_mps2: 1.5
  static_tilt_change_max_rad: 0.004
  static_rate_nsigma: 4.0
  static_rate_tol_radps: 0.003
  static_min_bias_sigma_radps: 0.0005   # zero-rate updates stop below this bias std
  static_sigma_min_radps: 0.0024
  # initialization, validity, robustness
  initial_bias_sigma_radps: 0.05
  initial_tilt_sigma_rad: 0.05
  valid_sigma_radps: 0.002
  converged_sigma_radps: 0.001
  max_gap_s: 0.05
  marginalize_yaw: true
  paper_zero_q3: true          # paper mode only (false: diagnostic without the q3 reset)

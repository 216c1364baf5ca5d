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
  # zero-rate update at rest; the rest detector is the one stillness detector (common/stillness.h)
  static_update: true
  stillness:                   # raw samples over 0.5 s; spreads = norms over the axes
    window_s: 0.5
    block_s: 0.0
    max_acc_std_mps2: 2.6      # loose: rotor vibration passes
    max_gyro_std_radps: 0.21
    max_gyro_mean_radps: 0.0   # off: the mean rate is tested against the bias estimate instead
    max_gravity_error_mps2: 0.0
    max_tilt_change_rad: 0.004 # the strong test: gravity direction between the window halves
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

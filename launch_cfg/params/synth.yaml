# lmsckf_synth / lmsckf::synth::SynthConfig (docs/synth.md). Every key is optional;
# these are the defaults. Use with: lmsckf_synth --config launch_cfg/params/synth.yaml --out DIR
traj_file: ""          # TUM file or EuRoC ground-truth CSV; empty = builtin
builtin: demo          # demo | circle | figure8
start_s: 0.0           # window start after the first pose [s]
duration_s: 10.0       # window length [s] (<= 0: to the end of traj_file)
knot_dt_s: 0.1         # spline knot spacing [s]
time_offset_ms: 0.0    # camera-IMU time offset t_d [ms]: images stamped t_d before their IMU capture time (stamp + t_d = IMU time)
difficulty: medium     # none | easy | medium | difficult | dark
light:                 # a light sweep instead of the difficulty's dark episodes
  staircase: []        # factors held step_s each, e.g. [1.0, 0.5, 0.3, 0.2, 0.1, 0.06, 0.03]; empty = off
  step_s: 6.0          # seconds per level
  ramp_s: 0.5          # log-cosine ramp at the start of each step [s]
bright_lead_s: 2.0     # no dark episode before this time [s]
seed: 1
blur: false            # auto-exposure in the dark -> motion blur
blur_subframes_max: 6
calib_dir: ""          # EuRoC folder with sensor.yaml files; empty = embedded EuRoC calibration
textures_dir: ""       # folders and/or image files separated by ':'; empty = tools/synth/textures of the checkout
texture_smoothing_texels: 0.0  # Gaussian low-pass (sigma, texels of 512 per texture) of every photo: smooth surfaces, few corners
threads: 2
force: false
png_compression: 1
sensor_profile: ""     # "" | mt9v034 (tuning family) | heldout (report family); sets every sensor key
                       # and blur: true first, keys given beside it override (docs/synth.md)
imu:
  noise: true
  biases: true
  gyro_noise_density: 1.6968e-4   # rad/s/sqrt(Hz)
  gyro_random_walk: 1.9393e-5     # rad/s^2/sqrt(Hz)
  acc_noise_density: 2.0e-3       # m/s^2/sqrt(Hz)
  acc_random_walk: 3.0e-3         # m/s^3/sqrt(Hz)
  gyro_bias_min_radps: 0.01
  gyro_bias_max_radps: 0.08
  acc_bias_min_mps2: 0.01
  acc_bias_max_mps2: 0.08
scene:
  wall_margin_m: 1.5
  floor_margin_m: 0.8
  ceiling_margin_m: 1.2
  min_room_size_m: 6.0
  objects: 16
  posters: 8
  clearance_m: 0.6
  ambient: 0.35
  light_spacing_m: 3.0
sensor:
  model: legacy          # legacy | emva1288 (docs/synth.md); the keys below are used by both
  target_mean_dn: 110.0
  full_well_e: 6000.0
  read_noise_e: 5.0
  gain: 1.0
  black_level_dn: 1.0
  exposure_ms: 5.0
  max_exposure_ms: 20.0
  vignetting_power: 2.0
  noise: true
  # emva1288 only (an error with model legacy); the values of sensor_profile mt9v034:
  # dark_current_eps: 200.0   # e-/s
  # dsnu_e: 8.0               # per-pixel dark offset, e- RMS (fixed per camera and seed)
  # column_fpn_e: 2.0         # per-column dark offset, e- RMS (fixed)
  # prnu: 0.01                # photo-response non-uniformity, relative RMS (fixed)
  # row_noise_e: 3.0          # per-row offset, e- RMS, new every frame
  # adc_noise_dn: 0.3         # noise after the gain, DN RMS
  # ae:                       # auto-exposure
  #   enabled: true
  #   target_mean_dn: 110.0
  #   tau_s: 0.15             # first-order lag
  #   delay_frames: 1
  #   gain_steps: [1.0, 2.0, 3.0, 4.0]
  #   min_exposure_ms: 0.1

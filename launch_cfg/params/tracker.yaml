# Stereo feature tracker (lmsckf::track::TrackerConfig), EuRoC defaults.
# Every key is optional; unknown keys are errors. See docs/tracker.md.

# Detection: FAST in a grid, only in cells that lack features
grid_rows: 4
grid_cols: 5
grid_min_per_cell: 6        # detect in a cell holding fewer tracks than this
grid_max_per_cell: 10       # a cell never holds more (longest tracks kept)
max_features: 200
fast_threshold: 10          # grey levels; the most the noise-relative threshold may be
fast_noise_factor: 0.0      # >0: FAST threshold = this x the measured cam0 noise sigma, clamped to [fast_threshold_min, fast_threshold]; 4 measured in docs/tracker.md
fast_threshold_min: 4
fast_retry_noise_factor: 0.0 # >0: a cell short of corners at the FAST threshold is searched again at this x the cam0 noise sigma (>= fast_threshold_min); 3 chosen on the TUNING smooth sweep, not yet the default (docs/tracker.md)
min_distance_px: 12.0
detect_border_px: 10
detect_block_frames: 5      # candidates without a stereo match block their spot this many frames

# Pyramidal KLT (pyramids built once per image, reused by every KLT call)
klt_window_px: 15            # 16 is 0.78x the KLT cost (OpenCV's SIMD) but cost ATE held out: docs/tracker.md, Speed
patch_window_px: 15          # patches of the appearance tests (ZNCC, birth alignment)
pyramid_levels: 3
klt_temporal_levels: 1       # temporal KLT (gyro-seeded) on levels 1-0; lost / forward-backward failures retried on all
klt_max_iterations: 30
klt_epsilon: 0.01           # level 0
klt_coarse_epsilon: 0.01    # levels 1 and up (px of that level); 0.1-0.2 is faster, see docs/tracker.md, Speed
klt_min_eig: 0.0001
forward_backward_check: true
forward_backward_px: 1.0
track_border_px: 3
klt_gain_compensation: true # previous image rescaled to the current mean grey before KLT (light ramps)
temporal_min_zncc: 0.9      # patch (patch_window_px) ZNCC, tracked vs previous patch (0 = off)
birth_min_zncc: 0.95        # patch (patch_window_px) ZNCC, tracked vs the patch at the track's birth (0 = off)
zncc_noise_aware: true      # scale the three ZNCC thresholds by what the image noise leaves a perfect match
zncc_noise_min_factor: 0.8  # ... but never by less than this
zncc_noise_from_stereo: true # ... with the noise also measured from the stereo matches of established tracks (docs/tracker.md)
new_min_signal_share: 0.8   # new corners need this share of their patch variance to be signal, not noise (0 = off)
birth_align: true           # align each track to its birth patch; drop it if that is > birth_max_drift_px away
birth_max_drift_px: 0.5
birth_align_correct: false  # and move it there (removes KLT's frame-to-frame drift)

# Stereo matching, left -> right, epipolar check E = [t]x R
stereo_epipolar_px: 2.0
stereo_default_depth_m: 0.0   # seed depth for new features; 0 = infinitely far
stereo_ambiguity_depth_m: 0.0 # >0: new features matched again from a seed at this depth must agree; 0 = off
stereo_min_depth_m: 0.1
stereo_min_zncc: 0.92         # patch (patch_window_px) ZNCC, cam0 vs cam1 patch (0 = off)
stereo_new_min_zncc: 0.92     # the same for a new feature's first match (occlusion-boundary corners)
stereo_new_lr_check_px: 0.0   # a new match tracked back cam1 -> cam0 must return within this (px; 0 = off)
stereo_new_min_gradient_zncc: 0.0  # >0: a new match needs this ZNCC of the patches' derivatives along the epipolar line; 0.6 measured in docs/tracker.md
require_stereo_for_new: true
# A new feature's first match: 1-D ZNCC search along its epipolar curve on a pyramid level, then KLT from there
stereo_search:
  level: 1                    # pyramid level of the search; 0 = off (KLT from the depth seed, whole pyramid)
  min_depth_m: 0.3            # the curve from infinity to this depth
  patch_radius_px: 4          # (2r+1)^2 ZNCC patch on that level
  min_zncc: 0.0               # >0: the best sample must reach this (noise-scaled on that level); 0 = the level-0 test judges
  level0_zncc: true           # the refined match also passes stereo_new_min_zncc on level 0

# Landmark check: each stereo track must stay one 3D point under a pose
# estimated from all of them (catches occlusion-boundary corners)
landmark_check:
  enabled: true
  gate_cam0_px: 1.0           # larger cam0 reprojection error: the track ends
  gate_cam1_px: 1.5           # larger cam1 error along the epipolar line (disparity): its cam1 observation is dropped
  min_count: 12               # fewer landmarks in view: no test this frame

# Gyro-aided two-point RANSAC on both cameras
ransac:
  threshold_px: 2.0           # distance to the epipolar line
  max_iterations: 100
  confidence: 0.995
  static_motion_px: 0.5       # median rotation-compensated motion below this: the camera is not translating
  seed: 12345                 # of the RANSAC draws; other seeds show the run-to-run spread (docs/evaluation.md)

# Gyro prior
imu_max_gap_s: 0.025
imu_buffer_size: 2000

# Track lifetime (0 = unlimited)
max_track_age: 0

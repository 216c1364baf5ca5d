# Low-light stereo enhancer (lmsckf::enhance::EnhanceConfig), read by
# lmsckf_enhance --config, the stereo_enhancer component and the `enhance`
# section of pipeline.yaml. Every key is optional (these are the defaults, except
# mode: EnhanceConfig's default is auto, the paper's filter while dark; the project
# runs noise_aware, as pipeline.yaml does); unknown keys are errors. See
# docs/enhance.md for how the values were chosen.

# reference | fast (= combined) | combined | homomorphic | clahe | bypass | auto | noise_aware
mode: noise_aware

# Homomorphic filter in the DCT domain (paper eqs. 2-6):
# H(u,v) = (r_h - r_l) * (1 - exp(-c * D^2 / d0^2)) + r_l, D^2 = u^2 + v^2 in DCT index units
homomorphic:
  r_h: 1.6                # high-frequency gain (paper)
  r_l: 0.3                # low-frequency gain = H at DC (paper)
  c: 1.5                  # transition sharpness (paper)
  d0: 5                   # cut-off; measured (with median_target 32): best SSIM on the unevenly lit set (docs/enhance.md)
  stretch_low_pct: 0.5    # exp(h)-1 is stretched to 0..255 between these percentiles,
  stretch_high_pct: 99.5  #   pooled over both images of the pair
  median_target: 32       # if the pooled median of the stretch is below this grey level, lift it there with
                          #   out = 255 t^gamma (gamma < 1; a few bright lights set the range); 0 = off
  fast_downsample: 0      # fast path grid factor for the low-pass part; 0 = from d0 (8 on EuRoC)

# CLAHE after the homomorphic filter; tile histograms pooled over both cameras
clahe:
  clip_limit: 4           # paper; OpenCV convention (multiple of the mean bin height)
  tiles_x: 8
  tiles_y: 8

# mode auto: enhance while the pooled mean grey of the pair is dark
auto:
  dark_enter_mean: 30     # switch on below this mean grey
  dark_leave_mean: 45     # switch off above this one (hysteresis)
  sample_step: 4          # the mean uses every 4th row and column

# mode noise_aware: the combined filter made noise-aware (docs/enhance.md, "Noise-aware mode");
# values chosen on the TUNING family (synthetic noisy dark frames, darkened real EuRoC frames)
noise_aware:
  noise_step: 8             # the noise estimator samples every 8th row and column (the tracker's step)
  denoise:                  # Gaussian blur before the high-emphasis branch, sigma from the measured noise:
    target_log_noise: 0.04  #   blur until the noise at the median grey, in ln(1 + I), falls to this
    min_sigma_px: 0.5       #   smaller blurs are skipped
    max_sigma_px: 3.0       #   cap (detail loss; the weights are sixteenths, so sigma 2 blurs like 1.6)
  destripe:                 # row noise and column pattern removed after the blur (they survive it whole):
    window_px: 16           #   offset = clipped deviation from a local quadratic fit over +-16 rows / columns (0 = off)
    clip_noise_factor: 3    #   deviations beyond 3x the white noise left after the blur are scene, not banding
  clip:                     # CLAHE clip = output_noise_target / predicted noise after the homomorphic stage,
    output_noise_target: 8  #   clamped to [min_clip, clahe.clip_limit]
    min_clip: 1
  decision:                 # enhance while dark (auto: hysteresis above) and
    min_snr: 0.5            #   signal std / noise sigma of the pooled grey values >= this;
    max_output_noise: 24    #   pass through when the predicted output noise exceeds this (0 = no check)

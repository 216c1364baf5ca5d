# Low-light stereo enhancer (lmsckf::enhance::EnhanceConfig), read by
# lmsckf_enhance --config, the stereo_enhancer component and the `enhance`
# section of pipeline.yaml. Every key is optional (these are the defaults);
# unknown keys are errors. See docs/enhance.md for how the values were chosen.

# reference | fast (= combined) | combined | homomorphic | clahe | bypass | auto
mode: auto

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

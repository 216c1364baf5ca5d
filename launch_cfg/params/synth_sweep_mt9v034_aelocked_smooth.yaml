# Light sweep on the TUNING family (docs/synth.md) with the auto-exposure at its limit and smooth surfaces: the
# mt9v034 camera at gain 2 (as synth_sweep_mt9v034_aelocked.yaml) in a scene whose photographs are low-passed
# (texture_smoothing_texels: 6, about 2.5 cm on a 2 m face), so that corners are few and weak: the property of
# the held-out photographs (large smooth areas) that the repository's dense textures lack. A tuning variant: the
# front end's parameters may be chosen on it; the REPORT family stays untouched.
# Usage: build/bin/lmsckf_synth --config launch_cfg/params/synth_sweep_mt9v034_aelocked_smooth.yaml --out /tmp/sweep_tsm
sensor_profile: mt9v034
seed: 7   # the scene and noise of synth_sweep_mt9v034_aelocked.yaml: only the textures differ
duration_s: 21.0
texture_smoothing_texels: 6.0
sensor:
  gain: 2.0
  target_mean_dn: 55  # radiance scale: the 100 % level at grey ~110 after the 2x gain
  ae: {enabled: false}
light:
  staircase: [1.0, 0.3, 0.1, 0.08, 0.06, 0.05, 0.03]
  step_s: 3.0
  ramp_s: 0.5

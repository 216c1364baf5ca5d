# Light sweep on the TUNING family (docs/synth.md) with the auto-exposure at its limit: the camera stays at
# the top of the chip's analog gain range (4x: the read noise in grey levels doubles against 2x) at its nominal
# exposure, in a scene dim enough that the 100 % level is exposed normally, so the light falls straight into the
# raw frames (5-10 % light: mean grey ~7-13, noise sigma ~2, the case of issue 14's clip).
# Usage: build/bin/lmsckf_synth --config launch_cfg/params/synth_sweep_mt9v034_aelocked_gain4.yaml --out /tmp/sweep_tl4
sensor_profile: mt9v034
seed: 8
duration_s: 21.0
sensor:
  gain: 4.0
  target_mean_dn: 27.5  # radiance scale: the 100 % level at grey ~110 after the 4x gain
  ae: {enabled: false}
light:
  staircase: [1.0, 0.3, 0.1, 0.08, 0.06, 0.05, 0.03]
  step_s: 3.0
  ramp_s: 0.5

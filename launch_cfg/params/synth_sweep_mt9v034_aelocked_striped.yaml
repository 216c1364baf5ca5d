# Light sweep on the TUNING family (docs/synth.md) with the auto-exposure at its limit and strong structured
# noise: the mt9v034 camera at gain 2 with 4x its row noise and 4x its column pattern (a camera without the
# chip's row-wise dark-column correction), so that the front end's parameters are chosen on a tuning variant
# whose noise is not white. 5-10 % light: mean grey ~7-13 as in synth_sweep_mt9v034_aelocked.yaml.
# Usage: build/bin/lmsckf_synth --config launch_cfg/params/synth_sweep_mt9v034_aelocked_striped.yaml --out /tmp/sweep_ts
sensor_profile: mt9v034
seed: 9
duration_s: 21.0
sensor:
  gain: 2.0
  target_mean_dn: 55  # radiance scale: the 100 % level at grey ~110 after the 2x gain
  row_noise_e: 12
  column_fpn_e: 8
  ae: {enabled: false}
light:
  staircase: [1.0, 0.3, 0.1, 0.08, 0.06, 0.05, 0.03]
  step_s: 3.0
  ramp_s: 0.5

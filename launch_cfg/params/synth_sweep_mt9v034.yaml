# Light sweep on the TUNING family (docs/synth.md): seven levels from 100 % to 3 % of the light, 6 s each
# (42 s). The auto-exposure follows each step with its lag; exposure.csv gives exposure, gain and light per
# frame. Usage: build/bin/lmsckf_synth --config launch_cfg/params/synth_sweep_mt9v034.yaml --out /tmp/sweep_t
sensor_profile: mt9v034
seed: 1
duration_s: 42.0
light:
  staircase: [1.0, 0.5, 0.3, 0.2, 0.1, 0.06, 0.03]
  step_s: 6.0
  ramp_s: 0.5

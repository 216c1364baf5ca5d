# TUNING family (docs/synth.md, "Two data families"): choose front-end parameters on clips like this one.
# MT9V034-class sensor (EMVA 1288 model, auto-exposure with lag and gain steps, motion blur), the `dark`
# light preset (plateaus of 10-16 s at 3-8 % of the light, 2.5 s ramps), seeds 1-999, the repository's
# textures. Usage (from the checkout root):
#   build/bin/lmsckf_synth --config launch_cfg/params/synth_mt9v034_dark.yaml --builtin figure8 --out /tmp/dark_t
# Options given on the command line (--traj, --seed, --duration, ...) override these keys.
sensor_profile: mt9v034
difficulty: dark
seed: 1
duration_s: 40.0

# Light sweep on the REPORT family (docs/synth.md) with the auto-exposure at its limit: the camera stays at
# its top gain (2x) at its nominal exposure, in a scene dim enough that the 100 % level is exposed normally, so the
# light falls straight into the raw frames (5-10 % light: mean grey ~7-12, the case of issue 14's clip).
# Usage: build/bin/lmsckf_synth --config launch_cfg/params/synth_sweep_heldout_aelocked.yaml --out /tmp/sweep_hl
sensor_profile: heldout
seed: 1020
duration_s: 21.0
sensor:
  gain: 2.0
  target_mean_dn: 50  # radiance scale: the 100 % level at grey ~100 after the 2x gain
  ae: {enabled: false}
light:
  staircase: [1.0, 0.3, 0.1, 0.08, 0.06, 0.05, 0.03]
  step_s: 3.0
  ramp_s: 0.5
textures_dir: "../shared/data/textures/opencv/aero1.jpg:../shared/data/textures/opencv/graf1.png:../shared/data/textures/opencv/starry_night.jpg:../shared/data/textures/skimage/astronaut.png:../shared/data/textures/skimage/camera.png:../shared/data/textures/skimage/chelsea.png:../shared/data/textures/skimage/coffee.png:../shared/data/textures/skimage/rocket.jpg"

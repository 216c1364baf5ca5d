# Light sweep on the REPORT family (docs/synth.md): the same seven levels, held-out sensor, seed and
# photographs (paths relative to the checkout root, see synth_heldout_dark.yaml). Usage:
#   build/bin/lmsckf_synth --config launch_cfg/params/synth_sweep_heldout.yaml --out /tmp/sweep_h
sensor_profile: heldout
seed: 1000
duration_s: 42.0
textures_dir: "../shared/data/textures/opencv/aero1.jpg:../shared/data/textures/opencv/graf1.png:../shared/data/textures/opencv/starry_night.jpg:../shared/data/textures/skimage/astronaut.png:../shared/data/textures/skimage/camera.png:../shared/data/textures/skimage/chelsea.png:../shared/data/textures/skimage/coffee.png:../shared/data/textures/skimage/rocket.jpg"
light:
  staircase: [1.0, 0.5, 0.3, 0.2, 0.1, 0.06, 0.03]
  step_s: 6.0
  ramp_s: 0.5

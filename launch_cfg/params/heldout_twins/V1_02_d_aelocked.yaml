# Held-out (REPORT family) twin of docs/evaluation.md, "Held-out family": never used to choose parameters.
# The camera at its auto-exposure limit (top gain 2, nominal exposure, a scene dim enough that full light is grey ~105),
# as in synth_sweep_heldout_aelocked.yaml: the difficult preset's dark episodes fall straight into the raw frames.
# Run from the checkout root with ../shared beside it: build/bin/lmsckf_synth --config launch_cfg/params/heldout_twins/V1_02_d_aelocked.yaml --out DIR
traj_file: ../shared/data/euroc_groundtruth/V1_02_medium.txt
sensor_profile: heldout
difficulty: difficult
seed: 1030
duration_s: 30
sensor:
  gain: 2.0
  target_mean_dn: 50
  ae: {enabled: false}
textures_dir: "../shared/data/textures/opencv/aero1.jpg:../shared/data/textures/opencv/graf1.png:../shared/data/textures/opencv/starry_night.jpg:../shared/data/textures/skimage/astronaut.png:../shared/data/textures/skimage/camera.png:../shared/data/textures/skimage/chelsea.png:../shared/data/textures/skimage/coffee.png:../shared/data/textures/skimage/rocket.jpg"

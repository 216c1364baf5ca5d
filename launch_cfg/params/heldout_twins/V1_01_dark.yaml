# Held-out (REPORT family) twin of docs/evaluation.md, "Held-out family": never used to choose parameters.
# Run from the checkout root with ../shared beside it: build/bin/lmsckf_synth --config launch_cfg/params/heldout_twins/V1_01_dark.yaml --out DIR
traj_file: ../shared/data/euroc_groundtruth/V1_01_easy.txt
sensor_profile: heldout
difficulty: dark
seed: 1011
duration_s: 40
textures_dir: "../shared/data/textures/opencv/aero1.jpg:../shared/data/textures/opencv/graf1.png:../shared/data/textures/opencv/starry_night.jpg:../shared/data/textures/skimage/astronaut.png:../shared/data/textures/skimage/camera.png:../shared/data/textures/skimage/chelsea.png:../shared/data/textures/skimage/coffee.png:../shared/data/textures/skimage/rocket.jpg"

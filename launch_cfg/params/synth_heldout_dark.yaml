# REPORT family (docs/synth.md, "Two data families"): acceptance numbers only, never tuning.
# The held-out sensor (other noise constants, slower auto-exposure, other gain steps), the `dark` light
# preset, seeds >= 1000 and the held-out photographs (not in tools/synth/textures). The texture paths are
# relative to the checkout root with ../shared beside it (/work/main); elsewhere pass --textures with
# absolute paths. Usage:
#   build/bin/lmsckf_synth --config launch_cfg/params/synth_heldout_dark.yaml --builtin figure8 --out /tmp/dark_h
sensor_profile: heldout
difficulty: dark
seed: 1000
duration_s: 40.0
textures_dir: "../shared/data/textures/opencv/aero1.jpg:../shared/data/textures/opencv/graf1.png:../shared/data/textures/opencv/starry_night.jpg:../shared/data/textures/skimage/astronaut.png:../shared/data/textures/skimage/camera.png:../shared/data/textures/skimage/chelsea.png:../shared/data/textures/skimage/coffee.png:../shared/data/textures/skimage/rocket.jpg"

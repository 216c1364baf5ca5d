# Everything on one host: replay -> enhancer -> tracker -> backend, with the
# gyro-bias corrector, and the example planner-side listener.
#   build/bin/lmsckf_launch launch_cfg/one_host.yaml --set dataset=DIR [--set rate=lossless]
#   build/bin/lmsckf_launch launch_cfg/one_host.yaml --set dataset=FILE.bag --set calib=PATH
# The replay publishes the calibration on the graph (/cam{0,1}/camera_info,
# /tf_static, /imu0/noise, transient local); the components take it from there.
domain_id: 0
transport: shm+udp
vars:
  dataset: ${graph_dir}/../tests/data/euroc_v101_excerpt
  # The replay's calibration: "" = the folder's own sensor.yaml files; a bag
  # carries none and needs one: a EuRoC folder, a Kalibr camchain-imucam.yaml
  # (imu.yaml beside it), an lmsckf calibration YAML, or "euroc" (embedded).
  calib: ""
  rate: realtime
  tum: /tmp/lmsckf_graph.tum
  # Listener: exit after this many poses (0 = run until the graph stops).
  count: "0"
  # Replay: play the clip this many times (stamps shifted, tools/soak.sh) and
  # inject these faults (lmsckf_replay --inject; "" = none).
  loop: "1"
  inject: ""
components:
  - name: stereo_enhancer
    exe: lmsckf_stereo_enhancer
    params: params/pipeline.yaml
    restart: on-failure
  - name: gyro_bias_corrector
    exe: lmsckf_gyro_bias_corrector
    params: params/pipeline.yaml
    restart: on-failure
  - name: feature_tracker
    exe: lmsckf_feature_tracker
    params: params/pipeline.yaml
    restart: on-failure
  - name: msckf_backend
    exe: lmsckf_msckf_backend
    params: params/pipeline.yaml
    restart: on-failure
  - name: odom_listener
    exe: lmsckf_odom_listener
    args: [--tum, "${tum}", --count, "${count}"]
    restart: on-failure
  - name: replay
    exe: lmsckf_replay
    args: [--dataset, "${dataset}", --calib, "${calib}", --rate, "${rate}", --loop, "${loop}", --inject, "${inject}",
           --wait-for,
           "stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend,odom_listener"]
    ends_graph: true

# Ablation: no gyro-bias corrector. Tracker and backend get no bias estimate
# (--no-bias), as lmsckf_run --no-bias-correction (plain S-MSCKF behaviour).
#   build/bin/lmsckf_launch launch_cfg/ablation_no_bias_corrector.yaml --set dataset=DIR
domain_id: 0
transport: shm+udp
vars:
  dataset: ${graph_dir}/../tests/data/euroc_v101_excerpt
  calib: ""  # the replay's calibration, as in one_host.yaml (a bag needs one)
  rate: realtime
  tum: /tmp/lmsckf_graph.tum
components:
  - name: stereo_enhancer
    exe: lmsckf_stereo_enhancer
    params: params/pipeline.yaml
    restart: on-failure
  - name: feature_tracker
    exe: lmsckf_feature_tracker
    params: params/pipeline.yaml
    args: [--no-bias]
    restart: on-failure
  - name: msckf_backend
    exe: lmsckf_msckf_backend
    params: params/pipeline.yaml
    args: [--no-bias]
    restart: on-failure
  - name: odom_listener
    exe: lmsckf_odom_listener
    args: [--tum, "${tum}"]
  - name: replay
    exe: lmsckf_replay
    args: [--dataset, "${dataset}", --calib, "${calib}", --rate, "${rate}", --wait-for,
           "stereo_enhancer,feature_tracker,msckf_backend,odom_listener"]
    ends_graph: true

# Ablation: no low-light enhancer. The tracker subscribes to the raw images
# (remap); everything else as in one_host.yaml. Same result as
# lmsckf_run --no-enhance.
#   build/bin/lmsckf_launch launch_cfg/ablation_no_enhancer.yaml --set dataset=DIR
domain_id: 0
transport: shm+udp
vars:
  dataset: ${graph_dir}/../tests/data/euroc_v101_excerpt
  calib: ""  # the replay's calibration, as in one_host.yaml (a bag needs one)
  rate: realtime
  tum: /tmp/lmsckf_graph.tum
components:
  - name: gyro_bias_corrector
    exe: lmsckf_gyro_bias_corrector
    params: params/pipeline.yaml
    restart: on-failure
  - name: feature_tracker
    exe: lmsckf_feature_tracker
    params: params/pipeline.yaml
    remap: {/cam0/image_enhanced: /cam0/image_raw, /cam1/image_enhanced: /cam1/image_raw}
    restart: on-failure
  - name: msckf_backend
    exe: lmsckf_msckf_backend
    params: params/pipeline.yaml
    restart: on-failure
  - name: odom_listener
    exe: lmsckf_odom_listener
    args: [--tum, "${tum}"]
  - name: replay
    exe: lmsckf_replay
    args: [--dataset, "${dataset}", --calib, "${calib}", --rate, "${rate}", --wait-for,
           "gyro_bias_corrector,feature_tracker,msckf_backend,odom_listener"]
    ends_graph: true

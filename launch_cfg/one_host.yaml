# Everything on one host: replay -> enhancer -> tracker -> backend, with the
# gyro-bias corrector, and the example planner-side listener.
#   build/bin/lmsckf_launch launch_cfg/one_host.yaml --set dataset=DIR [--set rate=lossless]
domain_id: 0
transport: shm+udp
vars:
  dataset: ${graph_dir}/../tests/data/euroc_v101_excerpt
  rate: realtime
  tum: /tmp/lmsckf_graph.tum
components:
  - name: stereo_enhancer
    exe: lmsckf_stereo_enhancer
    params: params/pipeline.yaml
    restart: on-failure
  - name: gyro_bias_corrector
    exe: lmsckf_gyro_bias_corrector
    params: params/pipeline.yaml
    args: [--calib, "${dataset}"]
    restart: on-failure
  - name: feature_tracker
    exe: lmsckf_feature_tracker
    params: params/pipeline.yaml
    args: [--calib, "${dataset}"]
    restart: on-failure
  - name: msckf_backend
    exe: lmsckf_msckf_backend
    params: params/pipeline.yaml
    args: [--calib, "${dataset}"]
    restart: on-failure
  - name: odom_listener
    exe: lmsckf_odom_listener
    args: [--tum, "${tum}"]
  - name: replay
    exe: lmsckf_replay
    args: [--dataset, "${dataset}", --rate, "${rate}", --wait-for,
           "stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend,odom_listener"]
    ends_graph: true

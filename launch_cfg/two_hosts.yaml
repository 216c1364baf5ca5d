# Sensor side on one host, estimator on another (UDPv4 between them; shared
# memory is used only between processes of the same host). Run on each host:
#   sensor host:    build/bin/lmsckf_launch launch_cfg/two_hosts.yaml --host sensor --set dataset=DIR
#   estimator host: build/bin/lmsckf_launch launch_cfg/two_hosts.yaml --host estimator
# Tracker and backend use the embedded EuRoC calibration unless given --calib DIR.
# Discovery is multicast (measured: matches in 0.1-0.2 s across network
# namespaces); where multicast is blocked, add `--peer <other host's IP>` to args.
domain_id: 7
transport: shm+udp
hosts:
  sensor: 10.77.0.1
  estimator: 10.77.0.2
vars:
  dataset: ${graph_dir}/../tests/data/euroc_v101_excerpt
  rate: realtime
  tum: /tmp/lmsckf_graph.tum
components:
  - name: replay
    host: sensor
    exe: lmsckf_replay
    args: [--dataset, "${dataset}", --rate, "${rate}", --wait-for,
           "stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend"]
    ends_graph: true
  - name: stereo_enhancer
    host: sensor
    exe: lmsckf_stereo_enhancer
    params: params/pipeline.yaml
    restart: on-failure
  - name: gyro_bias_corrector
    host: sensor
    exe: lmsckf_gyro_bias_corrector
    params: params/pipeline.yaml
    restart: on-failure
  - name: feature_tracker
    host: estimator
    exe: lmsckf_feature_tracker
    params: params/pipeline.yaml
    restart: on-failure
  - name: msckf_backend
    host: estimator
    exe: lmsckf_msckf_backend
    params: params/pipeline.yaml
  - name: odom_listener
    host: estimator
    exe: lmsckf_odom_listener
    args: [--tum, "${tum}"]

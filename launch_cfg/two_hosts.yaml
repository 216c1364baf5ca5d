# Sensor side on one host, estimator on another. Run on each host:
#   sensor host:    build/bin/lmsckf_launch launch_cfg/two_hosts.yaml --host sensor --set dataset=DIR|FILE.bag [--set calib=PATH]
#   estimator host: build/bin/lmsckf_launch launch_cfg/two_hosts.yaml --host estimator
# The estimator host needs no dataset and no calibration file: the replay
# publishes the calibration on the graph (/cam{0,1}/camera_info, /tf_static,
# /imu0/noise; reliable + transient local), and the gyro-bias corrector,
# tracker and backend wait for it ("waiting for calibration").
# (`--host sensor` = `--only replay,stereo_enhancer`; `--host estimator` =
# `--only gyro_bias_corrector,feature_tracker,msckf_backend,odom_listener`.)
# Transport shm+udp: shared memory between the processes of one host, UDPv4
# between the hosts (Fast DDS uses shared memory only towards participants of
# its own host). Only the sensor streams (images, /imu0), the components'
# status, the calibration and the backend's frame_ack cross the link; the gyro-bias corrector
# runs beside its consumers (tracker, backend), so its per-IMU-sample output
# stays on the estimator host.
# Discovery is multicast on the domain's standard ports (matches in
# 0.1-0.2 s across network namespaces, no route needed); where multicast is
# blocked, add `--peer <other host's IP>` to every component's args.
# Raise net.core.rmem_max/wmem_max to >= 4 MiB on both hosts.
# tests/graph/test_graph_netns.cpp runs exactly this file in two network
# namespaces (docs/dds.md, "Two hosts").
domain_id: 7
transport: shm+udp
hosts:
  sensor: 10.77.0.1
  estimator: 10.77.0.2
vars:
  dataset: ${graph_dir}/../tests/data/euroc_v101_excerpt
  rate: realtime
  # The replay's calibration: "" = the folder's own sensor.yaml files; a bag
  # needs one (EuRoC folder, Kalibr camchain-imucam.yaml, lmsckf calibration
  # YAML, or "euroc").
  calib: ""
  # Tracker/backend: release a frame whose IMU successor has not arrived after this.
  max_wait_ms: "200"
  tum: /tmp/lmsckf_graph.tum
  # Listener: exit after this many poses (0 = run until stopped).
  count: "0"
  # The replay starts once these report ready (add a planner's status name).
  wait_for: stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend,odom_listener
components:
  - name: replay
    host: sensor
    exe: lmsckf_replay
    args: [--dataset, "${dataset}", --calib, "${calib}", --rate, "${rate}", --wait-for, "${wait_for}"]
    ends_graph: true
  - name: stereo_enhancer
    host: sensor
    exe: lmsckf_stereo_enhancer
    params: params/pipeline.yaml
    restart: on-failure
  - name: gyro_bias_corrector
    host: estimator
    exe: lmsckf_gyro_bias_corrector
    params: params/pipeline.yaml
    restart: on-failure
  - name: feature_tracker
    host: estimator
    exe: lmsckf_feature_tracker
    params: params/pipeline.yaml
    args: [--max-wait-ms, "${max_wait_ms}"]
    restart: on-failure
  - name: msckf_backend
    host: estimator
    exe: lmsckf_msckf_backend
    params: params/pipeline.yaml
    args: [--max-wait-ms, "${max_wait_ms}"]
    restart: on-failure
  - name: odom_listener
    host: estimator
    exe: lmsckf_odom_listener
    args: [--tum, "${tum}", --count, "${count}"]
    restart: on-failure

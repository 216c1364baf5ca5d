# Component-graph tests: real processes (components, replay, listener) on a
# per-test domain id with shared-memory transport (test_graph.cpp), the
# two-host graph in two network namespaces over UDP (test_graph_netns.cpp,
# needs root: skips otherwise), a kill -9 + restart over shared memory
# (test_graph_shm_restart.cpp, with its peer process), the camera-IMU time
# offset on the graph (test_graph_time_offset.cpp), and the launcher when a
# component cannot be started (test_graph_launch.cpp).
if(NOT LMSCKF_BUILD_DDS)
  return()
endif()
lmsckf_executable(NAME lmsckf_test_shm_restart_peer SOURCES shm_restart_peer.cpp DEPS lmsckf_dds)
lmsckf_gtest(NAME test_graph SOURCES test_graph.cpp test_graph_netns.cpp test_graph_calibration.cpp
  test_graph_shm_restart.cpp test_graph_launch.cpp test_graph_time_offset.cpp DEPS lmsckf_dds TIMEOUT 240 LABELS graph)
add_dependencies(test_graph lmsckf_test_shm_restart_peer)
foreach(_t lmsckf_stereo_enhancer lmsckf_feature_tracker lmsckf_gyro_bias_corrector lmsckf_msckf_backend
           lmsckf_replay lmsckf_odom_listener lmsckf_run lmsckf_synth_tool lmsckf_launch lmsckf_folder_to_bag)
  if(TARGET ${_t})
    add_dependencies(test_graph ${_t})
  endif()
endforeach()

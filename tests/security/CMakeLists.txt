# DDS-Security of the graph (launch_cfg/one_host_secure.yaml, dds/security.h):
# secure lossless graph = plain trajectory, outsiders shut out, bad
# credentials refused at start; the two-host wire capture is in
# tests/graph/test_graph_netns.cpp (it needs that file's network namespaces).
if(NOT LMSCKF_BUILD_DDS)
  return()
endif()
lmsckf_gtest(NAME test_security SOURCES test_security.cpp DEPS lmsckf_dds TIMEOUT 240 LABELS graph)
foreach(_t lmsckf_stereo_enhancer lmsckf_feature_tracker lmsckf_gyro_bias_corrector lmsckf_msckf_backend
           lmsckf_replay lmsckf_odom_listener lmsckf_run lmsckf_synth_tool lmsckf_launch)
  if(TARGET ${_t})
    add_dependencies(test_security ${_t})
  endif()
endforeach()

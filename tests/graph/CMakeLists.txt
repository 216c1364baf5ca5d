# Component-graph tests: real processes (components, replay, listener) on a
# per-test domain id with shared-memory transport.
if(NOT LMSCKF_BUILD_DDS)
  return()
endif()
lmsckf_gtest(NAME test_graph SOURCES test_graph.cpp DEPS lmsckf_dds TIMEOUT 240 LABELS graph)
foreach(_t lmsckf_stereo_enhancer lmsckf_feature_tracker lmsckf_gyro_bias_corrector lmsckf_msckf_backend
           lmsckf_replay lmsckf_odom_listener lmsckf_run lmsckf_synth_tool)
  if(TARGET ${_t})
    add_dependencies(test_graph ${_t})
  endif()
endforeach()

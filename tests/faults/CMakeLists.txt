# The fault-injection suite (ctest label `faults`, docs/reliability.md): the
# launch graph launch_cfg/one_host.yaml under a paced replay of a synthetic
# stop-and-go clip, one fault per test (kills, dropped/garbled input, IMU gaps,
# a burst, a vanishing replay).
if(NOT LMSCKF_BUILD_DDS)
  return()
endif()
lmsckf_gtest(NAME test_faults SOURCES test_faults.cpp DEPS lmsckf_dds lmsckf_eval TIMEOUT 180 LABELS faults)
foreach(_t lmsckf_stereo_enhancer lmsckf_feature_tracker lmsckf_gyro_bias_corrector lmsckf_msckf_backend
           lmsckf_replay lmsckf_odom_listener lmsckf_synth_tool lmsckf_launch)
  if(TARGET ${_t})
    add_dependencies(test_faults ${_t})
  endif()
endforeach()

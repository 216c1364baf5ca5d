# DDS support tests: conversions (no network) and a two-process round trip
# over shared memory, isolated by a per-test domain id and topic prefix.
if(NOT LMSCKF_BUILD_DDS)
  return()
endif()
lmsckf_executable(NAME lmsckf_test_dds_peer SOURCES roundtrip_peer.cpp DEPS lmsckf_dds lmsckf_dataset)
lmsckf_gtest(NAME test_dds SOURCES test_conversions.cpp test_topics_qos.cpp test_roundtrip.cpp test_world_frame.cpp
  test_calibration_conversions.cpp test_type_support.cpp test_peer_monitor.cpp test_participant_id.cpp
  test_status_ready.cpp test_odometry_history.cpp
  DEPS lmsckf_dds lmsckf_dataset TIMEOUT 60 LABELS dds)
add_dependencies(test_dds lmsckf_test_dds_peer)

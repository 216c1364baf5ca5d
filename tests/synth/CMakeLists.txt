lmsckf_gtest(NAME test_synth
  SOURCES test_trajectory_imu.cpp test_render_geometry.cpp test_generate.cpp
  DEPS lmsckf_synth lmsckf_dataset)

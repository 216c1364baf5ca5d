lmsckf_gtest(NAME test_synth
  SOURCES test_trajectory_imu.cpp test_render_geometry.cpp test_generate.cpp test_legacy_output.cpp test_sensor_model.cpp test_light_exposure.cpp
  DEPS lmsckf_synth lmsckf_dataset)

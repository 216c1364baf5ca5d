lmsckf_gtest(NAME test_synth
  SOURCES test_trajectory_imu.cpp test_render_geometry.cpp test_generate.cpp test_legacy_output.cpp test_sensor_model.cpp test_light_exposure.cpp test_texture.cpp test_hold_still.cpp
  DEPS lmsckf_synth lmsckf_dataset)
# test_generate.cpp checks the output with the info tool.
if(TARGET lmsckf_dataset_info)
  add_dependencies(test_synth lmsckf_dataset_info)
endif()

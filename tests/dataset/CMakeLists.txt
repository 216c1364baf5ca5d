lmsckf_gtest(NAME test_dataset
  SOURCES test_camera_model.cpp test_euroc_reader.cpp test_bad_input.cpp test_ground_truth.cpp
    test_dataset_info_tool.cpp test_calibration_sources.cpp
  DEPS lmsckf_dataset opencv_calib3d)
lmsckf_gtest(NAME test_common
  SOURCES test_jpl_quaternion.cpp test_config.cpp test_statistics.cpp test_stillness.cpp
  DEPS lmsckf_common)
if(TARGET lmsckf_dataset_info)
  add_dependencies(test_dataset lmsckf_dataset_info)
endif()

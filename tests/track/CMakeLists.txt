lmsckf_gtest(NAME test_track
  SOURCES test_tracker_config.cpp test_gyro_integrator.cpp test_two_point_ransac.cpp test_stereo_geometry.cpp
          test_stereo_tracker_synthetic.cpp test_stereo_tracker_real.cpp
          test_patch_ncc.cpp
  DEPS lmsckf_track lmsckf_dataset)
if(TARGET lmsckf_track_tool)
  lmsckf_gtest(NAME test_track_tool SOURCES test_track_tool.cpp DEPS lmsckf_common opencv_imgcodecs opencv_videoio)
  add_dependencies(test_track_tool lmsckf_track_tool)
endif()

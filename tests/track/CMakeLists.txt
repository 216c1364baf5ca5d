lmsckf_gtest(NAME test_track
  SOURCES test_tracker_config.cpp test_gyro_integrator.cpp test_two_point_ransac.cpp test_stereo_geometry.cpp
          test_stereo_tracker_synthetic.cpp test_stereo_tracker_real.cpp
          test_patch_ncc.cpp test_patch_align.cpp test_image_noise.cpp test_landmark_check.cpp test_tracker_phases.cpp
          test_grid_detector.cpp test_epipolar_search.cpp
  DEPS lmsckf_track lmsckf_dataset)
if(TARGET lmsckf_track_tool)
  lmsckf_gtest(NAME test_track_tool SOURCES test_track_tool.cpp DEPS lmsckf_common opencv_imgcodecs opencv_videoio)
  add_dependencies(test_track_tool lmsckf_track_tool)
endif()
# The accuracy targets against a synthetic sequence's true geometry: needs the
# generator and its truth checker (core/synth/truth_checker.h), and the enhancer.
if(TARGET lmsckf_synth AND TARGET lmsckf_enhance)
  lmsckf_gtest(NAME test_track_truth SOURCES test_track_truth.cpp DEPS lmsckf_track lmsckf_synth lmsckf_enhance)
endif()

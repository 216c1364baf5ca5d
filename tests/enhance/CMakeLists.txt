lmsckf_gtest(NAME test_enhance
  SOURCES test_enhance_config.cpp test_homomorphic_filter.cpp test_stereo_clahe.cpp test_stereo_enhancer.cpp
          test_image_quality.cpp test_enhance_cli.cpp test_tone_mapping.cpp test_noise_aware.cpp test_evaluation_table.cpp
          test_enhance_data.h
  DEPS lmsckf_enhance opencv_imgcodecs opencv_video)
# test_enhance_cli.cpp runs the tool.
if(TARGET lmsckf_enhance_tool)
  add_dependencies(test_enhance lmsckf_enhance_tool)
endif()

lmsckf_gtest(NAME test_bias
  SOURCES test_attitude_kinematics.cpp test_gyro_bias_corrector.cpp test_bias_config.cpp test_bias_real_data.cpp
          test_bias_synthetic.cpp
  DEPS lmsckf_bias lmsckf_dataset lmsckf_synth)

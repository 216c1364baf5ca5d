lmsckf_executable(NAME lmsckf_gyro_bias SOURCES main.cpp DEPS lmsckf_bias lmsckf_dataset)

lmsckf_executable(NAME lmsckf_stereo_enhancer SOURCES main.cpp DEPS lmsckf_dds lmsckf_enhance)

lmsckf_executable(NAME lmsckf_msckf_backend SOURCES main.cpp DEPS lmsckf_dds lmsckf_msckf lmsckf_dataset)

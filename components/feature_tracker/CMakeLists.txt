lmsckf_executable(NAME lmsckf_feature_tracker SOURCES main.cpp DEPS lmsckf_dds lmsckf_track lmsckf_dataset)

lmsckf_executable(NAME lmsckf_dataset_info SOURCES main.cpp DEPS lmsckf_dataset)

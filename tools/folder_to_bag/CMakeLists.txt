lmsckf_executable(NAME lmsckf_folder_to_bag SOURCES main.cpp DEPS lmsckf_dataset_bag)

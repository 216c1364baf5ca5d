if(NOT LMSCKF_BUILD_DDS)
  return()
endif()
lmsckf_executable(NAME lmsckf_replay SOURCES main.cpp fault_injection.cpp DEPS lmsckf_dds lmsckf_pipeline lmsckf_dataset_bag)

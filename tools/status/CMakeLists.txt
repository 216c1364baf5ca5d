if(NOT LMSCKF_BUILD_DDS)
  return()
endif()
lmsckf_executable(NAME lmsckf_status SOURCES main.cpp DEPS lmsckf_dds)

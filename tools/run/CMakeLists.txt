lmsckf_executable(NAME lmsckf_run SOURCES main.cpp DEPS lmsckf_pipeline lmsckf_eval)

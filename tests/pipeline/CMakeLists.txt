lmsckf_gtest(NAME test_pipeline SOURCES test_pipeline.cpp DEPS lmsckf_pipeline lmsckf_synth)

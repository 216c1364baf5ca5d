lmsckf_gtest(NAME test_pipeline SOURCES test_pipeline.cpp test_real_static.cpp DEPS lmsckf_pipeline lmsckf_synth)

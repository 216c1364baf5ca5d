lmsckf_gtest(NAME test_pipeline
  SOURCES test_pipeline.cpp test_real_static.cpp test_ordered_inputs.cpp test_input_guard.cpp test_sequence_run.cpp
  DEPS lmsckf_pipeline lmsckf_synth)

lmsckf_gtest(NAME test_msckf
  SOURCES test_chi2.cpp test_jacobians.cpp test_propagation.cpp test_observability.cpp test_filter.cpp
          test_initialization.cpp test_dynamic_init.cpp test_health.cpp test_state.cpp test_msckf_config.cpp
          test_time_offset.cpp
  DEPS lmsckf_msckf lmsckf_dataset)

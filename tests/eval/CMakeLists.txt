lmsckf_gtest(NAME test_eval SOURCES test_association.cpp test_alignment.cpp test_metrics.cpp test_eval_tool.cpp
             DEPS lmsckf_eval)
add_dependencies(test_eval lmsckf_eval_tool)

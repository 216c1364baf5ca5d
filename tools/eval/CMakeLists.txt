# The core library already owns the target name lmsckf_eval, so the tool's
# target is lmsckf_eval_tool; the binary is still build/bin/lmsckf_eval.
lmsckf_executable(NAME lmsckf_eval_tool SOURCES main.cpp DEPS lmsckf_eval)
set_target_properties(lmsckf_eval_tool PROPERTIES OUTPUT_NAME lmsckf_eval)

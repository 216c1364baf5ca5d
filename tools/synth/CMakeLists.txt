# The core library owns the target name lmsckf_synth, so the tool's target is
# lmsckf_synth_tool; the binary is still build/bin/lmsckf_synth.
lmsckf_executable(NAME lmsckf_synth_tool SOURCES main.cpp DEPS lmsckf_synth)
set_target_properties(lmsckf_synth_tool PROPERTIES OUTPUT_NAME lmsckf_synth)

lmsckf_executable(NAME lmsckf_synth_stats SOURCES light_stats.cpp DEPS lmsckf_common opencv_core opencv_imgcodecs)

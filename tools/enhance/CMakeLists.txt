# The core library owns the target name lmsckf_enhance, so the tool's target is
# lmsckf_enhance_tool; the binary is still build/bin/lmsckf_enhance.
lmsckf_executable(NAME lmsckf_enhance_tool SOURCES main.cpp DEPS lmsckf_enhance opencv_imgcodecs)
set_target_properties(lmsckf_enhance_tool PROPERTIES OUTPUT_NAME lmsckf_enhance)

# The core library owns the target name lmsckf_track, so the tool's target is
# lmsckf_track_tool; the binary is still build/bin/lmsckf_track.
set(_srcs main.cpp track_drawing.cpp)
set(_deps lmsckf_track lmsckf_dataset opencv_imgcodecs opencv_imgproc opencv_videoio)
set(_defs "")
# Other stages are linked only when they are part of the build and their API exists.
if(TARGET lmsckf_enhance AND EXISTS ${PROJECT_SOURCE_DIR}/core/enhance/stereo_enhancer.h)
  list(APPEND _deps lmsckf_enhance)
  list(APPEND _defs LMSCKF_TRACK_WITH_ENHANCER=1)
endif()
if(TARGET lmsckf_synth AND EXISTS ${PROJECT_SOURCE_DIR}/core/synth/generator.h)
  list(APPEND _deps lmsckf_synth)
  list(APPEND _defs LMSCKF_TRACK_WITH_SYNTH=1)
endif()
lmsckf_executable(NAME lmsckf_track_tool SOURCES ${_srcs} DEPS ${_deps})
set_target_properties(lmsckf_track_tool PROPERTIES OUTPUT_NAME lmsckf_track)
if(_defs)
  target_compile_definitions(lmsckf_track_tool PRIVATE ${_defs})
endif()

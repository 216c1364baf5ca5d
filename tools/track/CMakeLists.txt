# The core library owns the target name lmsckf_track, so the tool's target is
# lmsckf_track_tool; the binary is still build/bin/lmsckf_track.
set(_track_deps lmsckf_track lmsckf_dataset opencv_imgcodecs opencv_imgproc)
# The enhancer is another stage; link it only once its API (StereoEnhancer) exists.
if(EXISTS ${PROJECT_SOURCE_DIR}/core/enhance/stereo_enhancer.h)
  list(APPEND _track_deps lmsckf_enhance)
endif()
lmsckf_executable(NAME lmsckf_track_tool SOURCES main.cpp track_drawing.cpp DEPS ${_track_deps})
set_target_properties(lmsckf_track_tool PROPERTIES OUTPUT_NAME lmsckf_track)
if(EXISTS ${PROJECT_SOURCE_DIR}/core/enhance/stereo_enhancer.h)
  target_compile_definitions(lmsckf_track_tool PRIVATE LMSCKF_TRACK_WITH_ENHANCER=1)
endif()

lmsckf_core_library(NAME synth DEPS lmsckf_common lmsckf_dataset opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
# The repository's textures, so the tool finds them from any working directory.
target_compile_definitions(lmsckf_synth PRIVATE LMSCKF_SYNTH_TEXTURES_DIR="${PROJECT_SOURCE_DIR}/tools/synth/textures")

lmsckf_core_library(NAME synth DEPS lmsckf_common lmsckf_dataset opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)

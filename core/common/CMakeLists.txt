lmsckf_core_library(NAME common DEPS Eigen3::Eigen yaml-cpp opencv_core)

lmsckf_core_library(NAME eval DEPS lmsckf_common lmsckf_dataset)

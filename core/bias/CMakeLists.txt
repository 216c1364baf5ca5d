lmsckf_core_library(NAME bias DEPS lmsckf_common lmsckf_dataset)

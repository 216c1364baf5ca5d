lmsckf_core_library(NAME msckf DEPS lmsckf_common lmsckf_dataset)

# One sub-folder per unit (see lmsckf_add_unit_subdirectories).
lmsckf_add_unit_subdirectories()

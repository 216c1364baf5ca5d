# The transport-free core: one library per pipeline stage, in pipeline order.
# None of these may link Fast DDS (checked at configure time).
set(LMSCKF_CORE_STAGES common dataset dataset_bag enhance track bias msckf eval synth pipeline)
set(_all)
foreach(_stage ${LMSCKF_CORE_STAGES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_stage}/CMakeLists.txt AND (NOT LMSCKF_UNITS OR _stage IN_LIST LMSCKF_UNITS))
    add_subdirectory(${_stage})
    list(APPEND _all lmsckf_${_stage})
  endif()
endforeach()
add_library(lmsckf_core INTERFACE)
target_link_libraries(lmsckf_core INTERFACE ${_all})

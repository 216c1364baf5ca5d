# The transport-free core: one library per pipeline stage, in pipeline order.
# None of these may link Fast DDS (checked at configure time).
set(LMSCKF_CORE_STAGES common dataset dataset_bag enhance track bias msckf eval synth pipeline)
set(_all)
# A partial configure (LMSCKF_UNITS) with the replay or the bag tool gets the bag reader they link.
set(_units ${LMSCKF_UNITS})
if(_units AND ("replay" IN_LIST _units OR "folder_to_bag" IN_LIST _units))
  list(APPEND _units dataset_bag)
endif()
foreach(_stage ${LMSCKF_CORE_STAGES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_stage}/CMakeLists.txt AND (NOT _units OR _stage IN_LIST _units))
    add_subdirectory(${_stage})
    list(APPEND _all lmsckf_${_stage})
  endif()
endforeach()
add_library(lmsckf_core INTERFACE)
target_link_libraries(lmsckf_core INTERFACE ${_all})

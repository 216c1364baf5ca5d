# Every sub-folder with a CMakeLists.txt is one test group (mirrors core/).
file(GLOB _children LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _children)
foreach(_c ${_children})
  get_filename_component(_unit ${_c} NAME)
  if(IS_DIRECTORY ${_c} AND EXISTS ${_c}/CMakeLists.txt AND (NOT LMSCKF_UNITS OR _unit IN_LIST LMSCKF_UNITS))
    add_subdirectory(${_c})
  endif()
endforeach()

# Small helpers shared by every folder.

# lmsckf_core_library(NAME <stage> DEPS <targets...>)
# One static library per pipeline stage, built from every .cpp in the calling
# folder. Include root is core/, so headers are included as "stage/file.h".
function(lmsckf_core_library)
  cmake_parse_arguments(A "" "NAME" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(_target lmsckf_${A_NAME})
  if(_srcs)
    add_library(${_target} STATIC ${_srcs})
    target_include_directories(${_target} PUBLIC ${PROJECT_SOURCE_DIR}/core)
    target_link_libraries(${_target} PUBLIC ${A_DEPS} PRIVATE lmsckf_warnings)
  else()
    add_library(${_target} INTERFACE)
    target_include_directories(${_target} INTERFACE ${PROJECT_SOURCE_DIR}/core)
    target_link_libraries(${_target} INTERFACE ${A_DEPS})
  endif()
  add_library(lmsckf::${A_NAME} ALIAS ${_target})
  set_property(GLOBAL APPEND PROPERTY LMSCKF_CORE_TARGETS ${_target})
endfunction()

# lmsckf_executable(NAME <exe> SOURCES <files...> DEPS <targets...>)
function(lmsckf_executable)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} lmsckf_warnings)
endfunction()

# lmsckf_gtest(NAME <test> SOURCES <files...> DEPS <targets...> [LABELS ...])
# Registers every TEST() of the binary with ctest (gtest_discover_tests), so
# ctest -j2 spreads them over both cores.
function(lmsckf_gtest)
  cmake_parse_arguments(A "" "NAME;TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main lmsckf_warnings)
  target_include_directories(${A_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${A_NAME} PRIVATE
    LMSCKF_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    LMSCKF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LMSCKF_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  # Sanitized code at -O1 runs several times slower (docs/quality.md): same tests, longer limits.
  if(LMSCKF_SANITIZE)
    math(EXPR A_TIMEOUT "${A_TIMEOUT} * 4")
  endif()
  # Whole graphs (labels graph, faults) never run beside each other under ctest -j: two of them that drew the
  # same DDS domain would mix their streams and statuses (the other tests still run in parallel with them).
  set(_lock "")
  if(A_LABELS MATCHES "graph|faults")
    set(_lock RESOURCE_LOCK dds_graph)
  endif()
  # Tests that need no DDS graph: the target core_tests builds them (and, through their add_dependencies, the
  # tools they run) for the sanitizer stage of CI (tools/sanitize.sh asan-ci).
  if(NOT A_LABELS MATCHES "dds|graph|faults")
    set_property(GLOBAL APPEND PROPERTY LMSCKF_CORE_TEST_TARGETS ${A_NAME})
  endif()
  include(GoogleTest)
  gtest_discover_tests(${A_NAME} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS}" ${_lock})
endfunction()

# The core must stay transport-free: no DDS header may appear under core/.
# (The core targets also never link Fast DDS; tests/core_is_transport_free
# checks the link interfaces.)
function(lmsckf_check_core_has_no_dds dir)
  file(GLOB_RECURSE _files CONFIGURE_DEPENDS ${dir}/*.h ${dir}/*.hpp ${dir}/*.cpp)
  foreach(_f ${_files})
    file(STRINGS ${_f} _hits REGEX "#[ \t]*include[ \t]*[<\"](fastdds|fastrtps|fastcdr)/")
    if(_hits)
      message(FATAL_ERROR "core/ must not include DDS headers: ${_f}: ${_hits}")
    endif()
  endforeach()
  get_property(_targets GLOBAL PROPERTY LMSCKF_CORE_TARGETS)
  foreach(_t ${_targets})
    get_target_property(_type ${_t} TYPE)
    if(_type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(_libs ${_t} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(_libs ${_t} LINK_LIBRARIES)
    endif()
    foreach(_l ${_libs})
      if(_l MATCHES "fastrtps|fastcdr|fastdds")
        message(FATAL_ERROR "core target ${_t} links ${_l}: the core must not link Fast DDS")
      endif()
    endforeach()
  endforeach()
endfunction()

# Adds every sub-folder of the calling folder that has a CMakeLists.txt (one
# tool, component or test group each), in name order, honouring LMSCKF_UNITS.
function(lmsckf_add_unit_subdirectories)
  file(GLOB _children LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _children)
  foreach(_c ${_children})
    get_filename_component(_unit ${_c} NAME)
    if(IS_DIRECTORY ${_c} AND EXISTS ${_c}/CMakeLists.txt AND (NOT LMSCKF_UNITS OR _unit IN_LIST LMSCKF_UNITS))
      add_subdirectory(${_c})
    endif()
  endforeach()
endfunction()

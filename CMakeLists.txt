cmake_minimum_required(VERSION 3.22)
project(lmsckf VERSION 0.1.0 LANGUAGES CXX)

# ---- Build defaults --------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Every executable (tools, components, tests) lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(LMSCKF_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(LMSCKF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LMSCKF_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)
option(LMSCKF_BUILD_DDS "Build the IDL types, DDS support and components" ON)
# Developers working on one part can configure only some folders, e.g.
# -DLMSCKF_UNITS="common;dataset;dataset_info" (core stages, tools, tests and
# components are matched by folder name). Empty: everything.
set(LMSCKF_UNITS "" CACHE STRING "Only these folders (empty = all)")

include(cmake/lmsckf_sanitize.cmake)  # LMSCKF_SANITIZE, LMSCKF_FUZZ

# Warnings apply to our targets only (not to generated IDL code).
add_library(lmsckf_warnings INTERFACE)
target_compile_options(lmsckf_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${LMSCKF_WERROR}>:-Werror>)

# ---- Dependencies (all from Debian's archive: tools/install_deps.sh) -------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d video calib3d videoio)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
include(cmake/lmsckf_rosbag.cmake)  # ROS 1 bags (core/dataset_bag): lmsckf::rosbag

include(cmake/lmsckf_helpers.cmake)

# ---- The transport-free core ----------------------------------------------
add_subdirectory(core)
lmsckf_check_core_has_no_dds(${CMAKE_CURRENT_SOURCE_DIR}/core)

# ---- DDS: IDL types, support library, components --------------------------
if(LMSCKF_BUILD_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/idl/CMakeLists.txt)
    add_subdirectory(idl)
  endif()
  add_subdirectory(components)
endif()

add_subdirectory(tools)

if(LMSCKF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  # Every test binary without the labels dds, graph, faults (cmake/lmsckf_helpers.cmake).
  get_property(_core_tests GLOBAL PROPERTY LMSCKF_CORE_TEST_TARGETS)
  add_custom_target(core_tests)
  add_dependencies(core_tests ${_core_tests})
endif()

if(CMAKE_UNITY_BUILD)
  lmsckf_apply_unity_skip()  # cmake/lmsckf_sanitize.cmake
endif()

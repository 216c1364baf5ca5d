# Sanitizer and fuzzing builds (docs/quality.md). Both instrument every target
# of the tree, so they are a build tree of their own, configured with clang:
#   -DLMSCKF_SANITIZE=address,undefined   AddressSanitizer + UndefinedBehaviorSanitizer
#   -DLMSCKF_SANITIZE=thread              ThreadSanitizer
#   -DLMSCKF_FUZZ=ON                      libFuzzer targets in tests/fuzz (with address,undefined)
# Every report halts the process (-fno-sanitize-recover=all): a finding fails
# the test that met it instead of scrolling by in a log.
set(LMSCKF_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined | thread (clang; empty = none)")
option(LMSCKF_FUZZ "Build the libFuzzer targets of tests/fuzz (clang, needs LMSCKF_SANITIZE=address,undefined)" OFF)

if(LMSCKF_SANITIZE OR LMSCKF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LMSCKF_SANITIZE / LMSCKF_FUZZ need clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
endif()

if(LMSCKF_SANITIZE)
  if(NOT LMSCKF_SANITIZE MATCHES "^(address,undefined|undefined,address|address|undefined|thread)$")
    message(FATAL_ERROR "LMSCKF_SANITIZE=${LMSCKF_SANITIZE}: use address,undefined or thread")
  endif()
  # -fno-omit-frame-pointer and debug info: readable stacks (file:line) in the reports. Line tables alone are
  # enough for that and build much faster than full -g (CI); -DLMSCKF_SANITIZE_DEBUG=-g for a debugger.
  set(LMSCKF_SANITIZE_DEBUG "-gline-tables-only" CACHE STRING "Debug-info flag of the sanitizer trees")
  add_compile_options(-fsanitize=${LMSCKF_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer
                      ${LMSCKF_SANITIZE_DEBUG})
  add_link_options(-fsanitize=${LMSCKF_SANITIZE})
  message(STATUS "Sanitizers: ${LMSCKF_SANITIZE}")
endif()

if(LMSCKF_FUZZ)
  if(NOT LMSCKF_SANITIZE MATCHES "address")
    message(FATAL_ERROR "LMSCKF_FUZZ=ON needs -DLMSCKF_SANITIZE=address,undefined (a fuzzer without ASan misses most bugs)")
  endif()
  # Coverage feedback for libFuzzer in every library; only the fuzz targets
  # link libFuzzer itself (-fsanitize=fuzzer), the tests keep gtest's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
  message(STATUS "libFuzzer targets: tests/fuzz")
endif()

# Unity builds (-DCMAKE_UNITY_BUILD=ON, the CI sanitizer tree: tools/sanitize.sh asan-ci) compile all files of a
# target as one translation unit. These files define a file-local helper under a name that another file of the
# same binary also uses, so they are compiled on their own (paths relative to the source root).
set(LMSCKF_UNITY_SKIP
  core/synth/hold_still.cpp                   # kPi (builtin_trajectories.cpp)
  tests/dataset/test_calibration_sources.cpp  # excerpt() (test_euroc_reader.cpp)
  tests/enhance/test_noise_aware.cpp          # withMode() (test_stereo_enhancer.cpp)
  tests/dds/test_status_ready.cpp             # shmOnly() (test_peer_monitor.cpp)
  tests/msckf/test_state.cpp                  # Scene, makeScene() (test_jacobians.cpp)
  tests/msckf/test_dynamic_init.cpp           # print() (test_filter.cpp)
  tests/pipeline/test_input_guard.cpp         # imu() (test_ordered_inputs.cpp)
  tests/synth/test_hold_still.cpp             # clipConfig() (test_generate.cpp)
)
# Called once every target exists (top-level CMakeLists.txt). A source file's properties belong to the directory
# that made its target, which is the file's own folder here.
function(lmsckf_apply_unity_skip)
  foreach(_f ${LMSCKF_UNITY_SKIP})
    get_filename_component(_dir ${PROJECT_SOURCE_DIR}/${_f} DIRECTORY)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/${_f} DIRECTORY ${_dir} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endforeach()
endfunction()

# Fuzzing (docs/quality.md). The entry points (fuzz_entries.h) are a library
# of their own, used by
#  - test_fuzz_regressions, in every build: replays the seed corpus and every
#    former crash input (corpus/<entry>/, regressions/<entry>/);
#  - with -DLMSCKF_FUZZ=ON (clang): one libFuzzer binary build/bin/fuzz_<entry>
#    per entry (tools/fuzz.sh runs them).
set(_entries imu_csv:imuCsv ground_truth:groundTruth image_list:imageList calibration:calibration config:config)
set(_srcs fuzz_entries.cpp)
set(_deps lmsckf_dataset lmsckf_pipeline)
set(_defs)
if(TARGET lmsckf_dataset_bag)
  list(APPEND _entries rosbag:rosbag)
  list(APPEND _deps lmsckf_dataset_bag)
  list(APPEND _defs LMSCKF_FUZZ_WITH_BAG=1)
endif()
if(TARGET lmsckf_dds)
  list(APPEND _entries dds_image:ddsImage dds_imu:ddsImu dds_features:ddsFeatures dds_gyro_bias:ddsGyroBias
       dds_odometry:ddsOdometry)
  list(APPEND _srcs fuzz_entries_dds.cpp)
  list(APPEND _deps lmsckf_dds)
  list(APPEND _defs LMSCKF_FUZZ_WITH_DDS=1)
endif()
if(NOT TARGET lmsckf_pipeline)
  return()
endif()

add_library(lmsckf_fuzz_entries STATIC ${_srcs})
target_link_libraries(lmsckf_fuzz_entries PUBLIC ${_deps} PRIVATE lmsckf_warnings)
target_include_directories(lmsckf_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(lmsckf_fuzz_entries PUBLIC ${_defs}
  PRIVATE LMSCKF_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

lmsckf_gtest(NAME test_fuzz_regressions SOURCES test_fuzz_regressions.cpp DEPS lmsckf_fuzz_entries)

if(LMSCKF_FUZZ)
  add_custom_target(fuzz_targets)  # all of them (tools/sanitize.sh asan-ci)
  foreach(_e ${_entries})
    string(REPLACE ":" ";" _pair ${_e})
    list(GET _pair 0 _name)
    list(GET _pair 1 _fn)
    add_executable(fuzz_${_name} fuzz_target.cpp)
    target_link_libraries(fuzz_${_name} PRIVATE lmsckf_fuzz_entries lmsckf_warnings)
    target_compile_definitions(fuzz_${_name} PRIVATE LMSCKF_FUZZ_ENTRY=${_fn})
    target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets fuzz_${_name})
  endforeach()
endif()

# The generated (binary) seeds: build/bin/fuzz_make_seeds tests/fuzz/corpus
if(TARGET lmsckf_dds AND TARGET lmsckf_dataset_bag)
  lmsckf_executable(NAME fuzz_make_seeds SOURCES make_seeds.cpp DEPS lmsckf_fuzz_entries opencv_imgcodecs)
  target_compile_definitions(fuzz_make_seeds PRIVATE LMSCKF_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
endif()

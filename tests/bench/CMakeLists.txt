# Benchmarks: every bench_<stage>.cpp becomes build/bin/bench_<stage>, linked
# against the whole core and Google Benchmark. Run them one core at a time:
#   taskset -c 0 build/bin/bench_<stage> --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
if(NOT LMSCKF_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_b ${_benches})
  get_filename_component(_name ${_b} NAME_WE)
  add_executable(${_name} ${_b})
  target_link_libraries(${_name} PRIVATE lmsckf_core benchmark::benchmark lmsckf_warnings)
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${_name} PRIVATE
    LMSCKF_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    LMSCKF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LMSCKF_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
endforeach()
# The DDS-Security cost model (docs/dds.md, "Cost of security"): OpenSSL, as Fast DDS' crypto plugin.
if(TARGET bench_dds_crypto)
  find_package(OpenSSL REQUIRED)
  target_link_libraries(bench_dds_crypto PRIVATE OpenSSL::Crypto)
  target_compile_options(bench_dds_crypto PRIVATE -Wno-deprecated-declarations)  # EVP_PKEY_new_mac_key, as Fast DDS
endif()

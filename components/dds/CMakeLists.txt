# lmsckf_dds: participant/transport setup, QoS presets, ROS 2 topic names,
# typed reader/writer helpers and IDL <-> core conversions. Include root is
# components/: #include "dds/participant.h".
file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lmsckf_dds STATIC ${_srcs})
target_include_directories(lmsckf_dds PUBLIC ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(lmsckf_dds PUBLIC lmsckf_idl lmsckf_common lmsckf_dataset Threads::Threads PRIVATE lmsckf_warnings)
add_library(lmsckf::dds ALIAS lmsckf_dds)
# DDS-Security enclave checks (dds/security.cpp): OpenSSL, as Fast DDS' plugins.
find_package(OpenSSL REQUIRED)
target_link_libraries(lmsckf_dds PRIVATE OpenSSL::Crypto)

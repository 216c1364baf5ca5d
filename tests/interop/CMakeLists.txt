# ROS 2 interoperability with a second DDS implementation: Eclipse Cyclone DDS
# (the DDS under ROS 2's rmw_cyclonedds; Debian's cyclonedds-dev + idlc).
# Built only when Cyclone is found. The types come from the project's idl/
# rewritten into ROS 2's DDS IDL (ros2_dds_idl.cmake) and compiled by idlc;
# the programs use Cyclone's C API:
#   lmsckf_cyclone_listener  subscribes /lmsckf/odometry as a ROS 2 node would
#   lmsckf_cyclone_driver    publishes /imu0, /cam0/image_raw, /cam1/image_raw
#                            as a ROS 2 camera/IMU driver would
# test_interop runs them against the Fast DDS graph.
if(NOT LMSCKF_BUILD_DDS)
  return()
endif()
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: the ROS 2 interoperability tools and test are skipped")
  return()
endif()
enable_language(C)
find_program(CYCLONE_IDLC idlc REQUIRED)

set(_idl_src ${PROJECT_SOURCE_DIR}/idl)
set(_ros2_idl ${CMAKE_CURRENT_BINARY_DIR}/ros2_idl)  # rewritten IDL
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)            # idlc output (.c/.h)
file(GLOB_RECURSE _idls CONFIGURE_DEPENDS ${_idl_src}/*.idl)
list(SORT _idls)
set(_rewritten)
foreach(_idl ${_idls})
  file(RELATIVE_PATH _rel ${_idl_src} ${_idl})
  add_custom_command(
    OUTPUT ${_ros2_idl}/${_rel}
    COMMAND ${CMAKE_COMMAND} -DIN=${_idl} -DOUT=${_ros2_idl}/${_rel} -P ${CMAKE_CURRENT_SOURCE_DIR}/ros2_dds_idl.cmake
    DEPENDS ${_idl} ${CMAKE_CURRENT_SOURCE_DIR}/ros2_dds_idl.cmake
    COMMENT "ROS 2 DDS IDL ${_rel}"
    VERBATIM)
  list(APPEND _rewritten ${_ros2_idl}/${_rel})
endforeach()
set(_c_sources)
foreach(_idl ${_idls})
  file(RELATIVE_PATH _rel ${_idl_src} ${_idl})
  get_filename_component(_dir ${_rel} DIRECTORY)
  get_filename_component(_name ${_rel} NAME_WE)
  # -f case-sensitive: ROS 2 members such as `Pose pose;`.
  add_custom_command(
    OUTPUT ${_gen}/${_dir}/${_name}.c ${_gen}/${_dir}/${_name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}/${_dir}
    COMMAND ${CYCLONE_IDLC} -f case-sensitive -Wno-implicit-extensibility -I ${_ros2_idl} -o ${_gen}/${_dir}
            ${_ros2_idl}/${_rel}
    DEPENDS ${_rewritten}
    COMMENT "idlc ${_rel}"
    VERBATIM)
  list(APPEND _c_sources ${_gen}/${_dir}/${_name}.c)
endforeach()
add_library(lmsckf_cyclone_types STATIC ${_c_sources})
target_include_directories(lmsckf_cyclone_types SYSTEM PUBLIC ${_gen})
target_link_libraries(lmsckf_cyclone_types PUBLIC CycloneDDS::ddsc)
target_compile_options(lmsckf_cyclone_types PRIVATE -w)

lmsckf_executable(NAME lmsckf_cyclone_listener SOURCES cyclone_listener.cpp DEPS lmsckf_cyclone_types)
lmsckf_executable(NAME lmsckf_cyclone_driver SOURCES cyclone_driver.cpp DEPS lmsckf_cyclone_types lmsckf_dataset_bag)
lmsckf_gtest(NAME test_interop SOURCES test_interop.cpp DEPS lmsckf_common TIMEOUT 240 LABELS graph)
foreach(_t lmsckf_cyclone_listener lmsckf_cyclone_driver lmsckf_stereo_enhancer lmsckf_feature_tracker
           lmsckf_gyro_bias_corrector lmsckf_msckf_backend lmsckf_replay lmsckf_odom_listener lmsckf_synth_tool)
  if(TARGET ${_t})
    add_dependencies(test_interop ${_t})
  endif()
endforeach()

# ROS 1 bag I/O (rosbag_storage + sensor_msgs) from Debian's archive, as the
# imported target lmsckf::rosbag. Debian ships rosbag_storage.pc, but it
# requires a pluginlib.pc that Debian's (ROS 2) pluginlib-dev does not ship,
# and the catkin-generated rosbag_storageConfig.cmake pulls in ament; so the
# headers and libraries are located directly. rosbag/bag.h includes
# pluginlib/class_loader.hpp, which Debian installs one level deeper
# (/usr/include/pluginlib/pluginlib/...), together with its own includes.
set(_lmsckf_rosbag_hint "install the Debian packages librosbag-storage-dev and libsensor-msgs-dev (tools/install_deps.sh)")
find_path(LMSCKF_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(LMSCKF_SENSOR_MSGS_INCLUDE_DIR sensor_msgs/Image.h)
find_path(LMSCKF_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(LMSCKF_CLASS_LOADER_INCLUDE_DIR class_loader/multi_library_class_loader.hpp PATH_SUFFIXES class_loader)
find_path(LMSCKF_RCUTILS_INCLUDE_DIR rcutils/logging_macros.h PATH_SUFFIXES rcutils)
find_path(LMSCKF_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(LMSCKF_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
set(_lmsckf_rosbag_libs)
foreach(_lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge boost_filesystem)
  find_library(LMSCKF_LIB_${_lib} ${_lib})
  if(NOT LMSCKF_LIB_${_lib})
    message(FATAL_ERROR "ROS 1 bag support: library ${_lib} not found; ${_lmsckf_rosbag_hint}")
  endif()
  list(APPEND _lmsckf_rosbag_libs ${LMSCKF_LIB_${_lib}})
endforeach()
set(_lmsckf_rosbag_dirs)
foreach(_v ROSBAG SENSOR_MSGS PLUGINLIB CLASS_LOADER RCUTILS RCPPUTILS AMENT_INDEX)
  if(NOT LMSCKF_${_v}_INCLUDE_DIR)
    message(FATAL_ERROR "ROS 1 bag support: headers of ${_v} not found; ${_lmsckf_rosbag_hint}")
  endif()
  list(APPEND _lmsckf_rosbag_dirs ${LMSCKF_${_v}_INCLUDE_DIR})
endforeach()
list(REMOVE_DUPLICATES _lmsckf_rosbag_dirs)
add_library(lmsckf::rosbag INTERFACE IMPORTED)
# Imported include dirs are SYSTEM: ROS headers do not break -Werror builds.
set_target_properties(lmsckf::rosbag PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${_lmsckf_rosbag_dirs}"
  INTERFACE_LINK_LIBRARIES "${_lmsckf_rosbag_libs}")
message(STATUS "ROS 1 bag support: ${LMSCKF_LIB_rosbag_storage}")

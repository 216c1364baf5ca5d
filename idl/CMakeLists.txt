# ROS 2 wire-compatible message types + the project's own (lmsckf_msgs),
# generated at BUILD time by fastddsgen into the build tree; nothing generated
# is committed. One fastddsgen run per .idl: fastddsgen also emits code for
# every included .idl, so each run writes into its own scratch folder and only
# the files of the .idl itself are copied to gen/<package>/msg/ (each type is
# compiled exactly once).
#   -cs       case-sensitive grammar (else `Pose pose;` is "already defined")
#   -typeros2 registered names package::msg::dds_::Name_ (C++ names unchanged)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(_idl_root ${CMAKE_CURRENT_SOURCE_DIR})
set(_gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(GLOB_RECURSE _idls CONFIGURE_DEPENDS ${_idl_root}/*.idl)
list(SORT _idls)

set(_sources)
foreach(_idl ${_idls})
  file(RELATIVE_PATH _rel ${_idl_root} ${_idl})         # sensor_msgs/msg/Image.idl
  get_filename_component(_dir ${_rel} DIRECTORY)         # sensor_msgs/msg
  get_filename_component(_name ${_rel} NAME_WE)          # Image
  string(REPLACE "/" "_" _tag ${_dir}_${_name})
  set(_scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch/${_tag})
  set(_out ${_gen_root}/${_dir})
  set(_files ${_out}/${_name}.h ${_out}/${_name}.cxx ${_out}/${_name}PubSubTypes.h ${_out}/${_name}PubSubTypes.cxx)
  # Regenerate when any IDL changes (includes are not tracked individually).
  add_custom_command(
    OUTPUT ${_files}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_scratch}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_scratch}/tmp ${_out}
    # -t: a private temp dir; parallel runs sharing the default one corrupt
    # each other's preprocessed input.
    COMMAND ${FASTDDSGEN} -cs -typeros2 -replace -I ${_idl_root} -t ${_scratch}/tmp -d ${_scratch} ${_idl}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_scratch}/${_name}.h ${_scratch}/${_name}.cxx
            ${_scratch}/${_name}PubSubTypes.h ${_scratch}/${_name}PubSubTypes.cxx ${_out}/
    DEPENDS ${_idls}
    COMMENT "fastddsgen ${_rel}"
    VERBATIM)
  list(APPEND _sources ${_out}/${_name}.cxx ${_out}/${_name}PubSubTypes.cxx)
endforeach()

# Generated code: compiled without the project's warning flags (lmsckf_warnings).
add_library(lmsckf_idl STATIC ${_sources})
target_include_directories(lmsckf_idl SYSTEM PUBLIC ${_gen_root})
target_link_libraries(lmsckf_idl PUBLIC fastrtps fastcdr)
target_compile_options(lmsckf_idl PRIVATE -w)
add_library(lmsckf::idl ALIAS lmsckf_idl)

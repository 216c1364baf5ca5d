# cmake -DIN=idl/sensor_msgs/msg/Image.idl -DOUT=.../Image.idl -P ros2_dds_idl.cmake
# Rewrites one of the project's IDL files (idl/, the ROS 2 message shapes) into
# the IDL that ROS 2's rosidl_generator_dds_idl emits for it: every type inside
# an extra module dds_ and named with a trailing underscore, so Cyclone's idlc
# registers it as ROS 2 does on the wire ("sensor_msgs::msg::dds_::Image_",
# the name fastddsgen -typeros2 gives the project's Fast DDS types). One source
# of the shapes (idl/), nothing copied by hand.
file(READ ${IN} _idl)
string(REGEX REPLACE "module msg {" "module msg { module dds_ {" _idl "${_idl}")
string(REGEX REPLACE "struct ([A-Za-z0-9_]+) {" "struct \\1_ {" _idl "${_idl}")
string(REGEX REPLACE "([A-Za-z0-9_]+)::msg::([A-Za-z0-9_]+)" "\\1::msg::dds_::\\2_" _idl "${_idl}")
# One more closing brace for the added module (the others shift by one level).
string(APPEND _idl "};\n")
file(WRITE ${OUT}.tmp "${_idl}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)

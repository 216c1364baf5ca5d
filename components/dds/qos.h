#pragma once
// QoS presets. Durability is always set explicitly: in Fast DDS 2.9 a
// writer's default is TRANSIENT_LOCAL, which would make every sensor stream
// keep history for late joiners.
//   sensor streams (images, IMU, features, bias): VOLATILE, keep-last depth,
//     BEST_EFFORT (ROS 2 "sensor data") or RELIABLE (lossless replay). Note
//     a BEST_EFFORT writer does not match a RELIABLE reader.
//   estimates (odometry, status): RELIABLE + TRANSIENT_LOCAL, so a planner
//     that joins late still receives the latest odometry; a ROS 2 reader
//     with the default (volatile) QoS matches it too.
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

#include "common/config.h"

namespace lmsckf::dds {

struct StreamQos {
  bool reliable = true;
  bool transient_local = false;
  int depth = 10;  ///< keep-last history depth (writer and reader)

  static StreamQos sensor(bool reliable, int depth) { return {reliable, false, depth}; }
  static StreamQos estimate(int depth) { return {true, true, depth}; }
  /// Keys: reliable, transient_local, depth (starting from `defaults`).
  static StreamQos fromYaml(const ConfigNode& node, StreamQos defaults);
};

eprosima::fastdds::dds::DataWriterQos writerQos(const StreamQos& q);
eprosima::fastdds::dds::DataReaderQos readerQos(const StreamQos& q);

}  // namespace lmsckf::dds

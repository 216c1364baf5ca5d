#pragma once
// Topic names. ROS 2 (rmw_fastrtps) maps a ROS topic "/cam0/image_raw" to the
// DDS topic "rt/cam0/image_raw"; we name every topic the ROS way and convert
// once here, so a ROS 2 node on the same domain sees the same topics.
#include <map>
#include <string>

namespace lmsckf::dds {

/// "/cam0/image_raw" or "cam0/image_raw" -> "rt/cam0/image_raw". Throws
/// InputError for an empty name, "//" or a trailing "/".
std::string rosTopic(const std::string& ros_name);

/// The graph's default ROS topic names (before remapping).
namespace topic {
inline const std::string kCam0Raw = "/cam0/image_raw";
inline const std::string kCam1Raw = "/cam1/image_raw";
inline const std::string kImu = "/imu0";
inline const std::string kCam0Enhanced = "/cam0/image_enhanced";
inline const std::string kCam1Enhanced = "/cam1/image_enhanced";
inline const std::string kImuCompensated = "/imu0/compensated";
inline const std::string kGyroBias = "/lmsckf/gyro_bias";
inline const std::string kFeatures = "/lmsckf/features";
inline const std::string kOdometry = "/lmsckf/odometry";
inline const std::string kStatus = "/lmsckf/status";
inline const std::string kFrameAck = "/lmsckf/frame_ack";
// Calibration (transient local, dds/calibration_topics.h).
inline const std::string kCam0Info = "/cam0/camera_info";
inline const std::string kCam1Info = "/cam1/camera_info";
inline const std::string kTfStatic = "/tf_static";
inline const std::string kImuNoise = "/imu0/noise";
}  // namespace topic

/// ROS-style remaps "from:=to" (both ROS names). Unmapped names pass through.
class Remaps {
 public:
  /// Parses "from:=to"; throws InputError naming the argument otherwise.
  void add(const std::string& rule);
  void set(const std::string& from, const std::string& to) { map_[from] = to; }
  std::string resolve(const std::string& ros_name) const;
  const std::map<std::string, std::string>& all() const { return map_; }

 private:
  std::map<std::string, std::string> map_;
};

}  // namespace lmsckf::dds

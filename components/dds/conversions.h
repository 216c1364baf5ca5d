#pragma once
// IDL <-> core conversions. Everything that arrives from the network is
// validated: a wrong encoding, size, step or a non-finite number throws
// InputError naming `source` (normally the DDS topic) with its InputFault
// (common/error.h), never crashes; the components then drop it under the
// input policy (pipeline/input_guard.h, dds/input_status.h).
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>

#include "common/feature_frame.h"
#include "common/gyro_bias_estimate.h"
#include "common/odometry.h"
#include "common/types.h"
#include "dds/messages.h"

namespace lmsckf::dds {

/// ROS Time {int32 sec; uint32 nanosec in [0, 1e9)}. Throws InputError when
/// t_ns is outside the int32-seconds range.
builtin_interfaces::msg::Time toTimeMsg(int64_t t_ns);
/// Throws InputError(source) when nanosec >= 1e9.
int64_t fromTimeMsg(const builtin_interfaces::msg::Time& t, const std::string& source = "time");

/// {stamp, frame_id}. Throws as toTimeMsg.
std_msgs::msg::Header toHeaderMsg(int64_t t_ns, const std::string& frame_id);

/// mono8 (CV_8UC1) only, for now: the EuRoC cameras are monochrome and every
/// core stage works on mono8; other encodings are rejected, not converted.
inline const std::string kMono8 = "mono8";

/// Packs a CV_8UC1 image (step = width, rows copied even if the Mat is a ROI).
/// Throws InputError for an empty or non-mono8 Mat.
void toImageMsg(const cv::Mat& mono8, int64_t t_ns, const std::string& frame_id, sensor_msgs::msg::Image& out);
sensor_msgs::msg::Image toImageMsg(const cv::Mat& mono8, int64_t t_ns, const std::string& frame_id);
/// Deep copy into a CV_8UC1 Mat. Rejects encoding != mono8, zero size,
/// step < width, data.size() != step * height, is_bigendian not 0/1.
/// `allow_empty`: a 0x0 image with no data is accepted and gives an empty
/// Mat (how the graph marks a missing right image).
cv::Mat fromImageMsg(const sensor_msgs::msg::Image& msg, const std::string& source, bool allow_empty = false);
/// The 0x0 "no image" message.
sensor_msgs::msg::Image emptyImageMsg(int64_t t_ns, const std::string& frame_id);

/// orientation_covariance[0] = -1: "no orientation estimate" (ROS convention);
/// the other covariances are zero = unknown.
sensor_msgs::msg::Imu toImuMsg(const ImuSample& s, const std::string& frame_id);
/// Rejects non-finite rates or accelerations.
ImuSample fromImuMsg(const sensor_msgs::msg::Imu& msg, const std::string& source);

lmsckf_msgs::msg::TrackedFeatures toFeaturesMsg(const FeatureFrame& f, const std::string& frame_id);
/// Rejects non-finite coordinates and duplicate ids.
FeatureFrame fromFeaturesMsg(const lmsckf_msgs::msg::TrackedFeatures& msg, const std::string& source);

lmsckf_msgs::msg::GyroBias toGyroBiasMsg(const GyroBiasEstimate& b, const std::string& frame_id);
/// Rejects non-finite values.
GyroBiasEstimate fromGyroBiasMsg(const lmsckf_msgs::msg::GyroBias& msg, const std::string& source);

/// header.frame_id = world frame, child_frame_id = body frame; covariances
/// row-major 6x6 in ROS order.
nav_msgs::msg::Odometry toOdometryMsg(const OdometryEstimate& o, const std::string& world_frame,
                                      const std::string& body_frame);
/// For listeners (planner side). Rejects non-finite pose values and a zero quaternion.
OdometryEstimate fromOdometryMsg(const nav_msgs::msg::Odometry& msg, const std::string& source);

}  // namespace lmsckf::dds

#pragma once
// IDL <-> core conversions of the calibration messages (the transport-free
// part is dataset/camera_info.h and dataset/calibration_assembler.h).
#include <string>
#include <vector>

#include "dataset/calibration.h"
#include "dataset/calibration_assembler.h"
#include "dataset/camera_info.h"
#include "dds/messages.h"

namespace lmsckf::dds {

sensor_msgs::msg::CameraInfo toCameraInfoMsg(const CameraInfo& info, int64_t t_ns);
/// Copies the fields (no validation: cameraModelFromInfo does that).
CameraInfo fromCameraInfoMsg(const sensor_msgs::msg::CameraInfo& msg);

/// One TransformStamped per FrameTransform (rotation as a unit Hamilton quaternion).
tf2_msgs::msg::TFMessage toTfMessage(const std::vector<FrameTransform>& transforms, int64_t t_ns);
/// Throws InputError(source) for a non-finite value or a quaternion whose
/// norm is not within 1e-6 of 1 (it is normalized then).
std::vector<FrameTransform> fromTfMessage(const tf2_msgs::msg::TFMessage& msg, const std::string& source);

lmsckf_msgs::msg::ImuNoise toImuNoiseMsg(const ImuCalibration& imu, const std::string& frame_id, int64_t t_ns);
/// Throws InputError(source) unless every value is finite and positive.
ImuCalibration fromImuNoiseMsg(const lmsckf_msgs::msg::ImuNoise& msg, const std::string& source);

}  // namespace lmsckf::dds

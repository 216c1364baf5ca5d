#pragma once
// The fields of ROS 2's sensor_msgs/msg/CameraInfo that describe a camera,
// without any transport (components/dds converts them to and from the DDS
// type), and the mapping to CameraModel:
//   K = [fu 0 cu; 0 fv cv; 0 0 1] row-major, D = distortion coefficients,
//   distortion_model "plumb_bob" (D = k1 k2 p1 p2 k3, k3 must be 0: the
//   radial-tangential model has 4) or "equidistant" (D = k1..k4, OpenCV
//   fisheye / Kalibr equidistant). The graph works on raw (unrectified)
//   images: R and P are written as identity and [K | 0] and not read.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dataset/camera_model.h"

namespace lmsckf {

/// The fields of ROS 2 sensor_msgs/msg/CameraInfo the pipeline uses, transport-free (units: px).
struct CameraInfo {
  std::string frame_id;  ///< header.frame_id (the camera's optical frame)
  uint32_t height = 0;   ///< px
  uint32_t width = 0;    ///< px
  std::string distortion_model;
  std::vector<double> d;
  std::array<double, 9> k{};   ///< row-major 3x3
  std::array<double, 9> r{};   ///< rectification rotation, row-major
  std::array<double, 12> p{};  ///< projection, row-major 3x4
};

/// ROS distortion_model names.
inline const std::string kPlumbBob = "plumb_bob";
inline const std::string kEquidistant = "equidistant";

/// The CameraInfo of an unrectified camera: K and D from the model, R = I, P = [K 0].
CameraInfo toCameraInfo(const CameraModel& model, const std::string& frame_id);
/// Throws InputError(source) naming the field: zero or non-finite K (an
/// uncalibrated camera), skew, a K whose last row is not [0 0 1], zero size,
/// an unknown distortion_model, the wrong number of coefficients, k3 != 0.
CameraModel cameraModelFromInfo(const CameraInfo& info, const std::string& source);

}  // namespace lmsckf

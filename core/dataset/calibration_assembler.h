#pragma once
// The stereo calibration as it travels on a ROS-style graph, without any
// transport (components/dds has the DDS adapter):
//   /cam0/camera_info, /cam1/camera_info   CameraInfo (dataset/camera_info.h)
//   /tf_static                             static transforms parent -> child (p_parent = T * p_child):
//                                          imu0 -> cam0, imu0 -> cam1 (required), base_link -> imu0
//                                          (optional: the body frame, identity when absent)
//   /imu0/noise                            the IMU noise model (ImuCalibration without T_B_I)
// CalibrationAssembler collects the pieces in any order and repetition, and
// says what is missing until all are there.
#include <optional>
#include <string>
#include <vector>

#include "dataset/calibration.h"
#include "dataset/camera_info.h"

namespace lmsckf {

/// Frame ids of the graph (tf2 names, ROS 2 REP 105 for the body frame).
namespace frame {
inline const std::string kImu = "imu0";
inline const std::string kCam0 = "cam0";
inline const std::string kCam1 = "cam1";
inline const std::string kBody = "base_link";
}  // namespace frame

/// One static transform: p_parent = T_parent_child * p_child (tf2's convention).
struct FrameTransform {
  std::string parent;
  std::string child;
  Eigen::Isometry3d T_parent_child = Eigen::Isometry3d::Identity();
};

/// base_link -> imu0, imu0 -> cam0, imu0 -> cam1 of `calib`.
std::vector<FrameTransform> calibrationTransforms(const StereoCalibration& calib);

/// Collects the calibration pieces as they arrive on the graph (two CameraInfo, the static transforms, the IMU
/// noise) and builds the StereoCalibration once all are there. Copies what it is given; not thread-safe.
class CalibrationAssembler {
 public:
  /// cam 0 or 1. Throws InputError(source) for a camera_info that does not
  /// describe a camera (cameraModelFromInfo) or a size other than the other camera's.
  void setCameraInfo(int cam, const CameraInfo& info, const std::string& source);
  /// Keeps the transforms between the graph's frames (either direction);
  /// others are ignored (a tf tree carries many). True when it was kept.
  bool setTransform(const FrameTransform& t);
  /// rate_hz and the four noise values of `noise` (its T_B_I is ignored).
  void setImuNoise(const ImuCalibration& noise);

  bool complete() const { return missing().empty(); }
  /// What is still missing, e.g. "cam1 camera_info, tf imu0->cam1"; "" when complete.
  std::string missing() const;
  /// The calibration; throws std::logic_error when not complete().
  StereoCalibration calibration() const;

 private:
  std::optional<CameraModel> cam_[2];
  std::optional<Eigen::Isometry3d> T_I_C_[2];
  Eigen::Isometry3d T_B_I_ = Eigen::Isometry3d::Identity();
  std::optional<ImuCalibration> imu_;
};

/// "" when `a` and `b` describe the same sensors (transforms to 1e-9 m /
/// 1e-9 in rotation-matrix entries, intrinsics and distortion to 1e-9
/// relative, equal sizes and models, IMU rate and noise to 1e-9 relative);
/// else the first difference, e.g. "cam0 fu 458.654 -> 460".
std::string calibrationDifference(const StereoCalibration& a, const StereoCalibration& b);

}  // namespace lmsckf

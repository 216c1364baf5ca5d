#pragma once
// Pinhole camera with radial-tangential (OpenCV plumb_bob, k1 k2 p1 p2) or
// equidistant (Kannala-Brandt / OpenCV fisheye, k1..k4) distortion, as EuRoC's
// sensor.yaml describes them.
//
// Coordinates: a point p_C in the camera frame (z forward) projects to the
// normalized undistorted plane x_n = p_C.xy / p_C.z, then to distorted
// normalized x_d = distort(x_n), then to pixels u = K x_d.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace lmsckf {

/// The lens models of EuRoC/Kalibr calibrations (ROS: plumb_bob, equidistant).
enum class DistortionModel { kRadialTangential, kEquidistant };

/// "radial-tangential" / "radtan" / "plumb_bob" or "equidistant" / "fisheye";
/// throws InputError(source) for anything else.
DistortionModel parseDistortionModel(const std::string& name, const std::string& source);
/// "radial-tangential" or "equidistant" (EuRoC's spelling).
std::string toString(DistortionModel model);

/// Pinhole intrinsics (px) + radial-tangential or equidistant distortion; projects and undistorts. A value
/// type, thread-safe for const use.
class CameraModel {
 public:
  CameraModel() = default;
  CameraModel(int width, int height, const Eigen::Vector4d& fu_fv_cu_cv, DistortionModel model,
              const Eigen::Vector4d& distortion);

  int width() const { return width_; }
  int height() const { return height_; }
  double fu() const { return k_(0); }
  double fv() const { return k_(1); }
  double cu() const { return k_(2); }
  double cv() const { return k_(3); }
  const Eigen::Vector4d& intrinsics() const { return k_; }
  const Eigen::Vector4d& distortion() const { return d_; }
  DistortionModel distortionModel() const { return model_; }

  /// Normalized undistorted -> normalized distorted.
  Eigen::Vector2d distort(const Eigen::Vector2d& x_n) const;
  /// 2x2 Jacobian of distort() at x_n.
  Eigen::Matrix2d distortJacobian(const Eigen::Vector2d& x_n) const;
  /// Normalized distorted -> normalized undistorted (Gauss-Newton on distort()).
  Eigen::Vector2d undistort(const Eigen::Vector2d& x_d) const;

  /// Pixel -> normalized undistorted coordinates.
  Eigen::Vector2d pixelToNormalized(const Eigen::Vector2d& uv_px) const;
  /// Normalized undistorted -> pixel.
  Eigen::Vector2d normalizedToPixel(const Eigen::Vector2d& x_n) const;

  /// Projects a point in the camera frame; nullopt behind the camera (z <= 1e-6).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_C) const;
  /// Unit-less bearing [x_n, y_n, 1] of a pixel.
  Eigen::Vector3d unproject(const Eigen::Vector2d& uv_px) const;

  bool isInImage(const Eigen::Vector2d& uv_px, double border_px = 0.0) const {
    return uv_px.x() >= border_px && uv_px.y() >= border_px && uv_px.x() <= width_ - 1 - border_px &&
           uv_px.y() <= height_ - 1 - border_px;
  }

 private:
  int width_ = 0;
  int height_ = 0;
  Eigen::Vector4d k_ = Eigen::Vector4d::Zero();  // fu, fv, cu, cv
  DistortionModel model_ = DistortionModel::kRadialTangential;
  Eigen::Vector4d d_ = Eigen::Vector4d::Zero();
};

}  // namespace lmsckf

#include "dataset/camera_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "common/error.h"

namespace lmsckf {

DistortionModel parseDistortionModel(const std::string& name, const std::string& source) {
  std::string n;
  for (char ch : name) n.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  if (n == "radial-tangential" || n == "radtan" || n == "plumb_bob" || n == "radial_tangential")
    return DistortionModel::kRadialTangential;
  if (n == "equidistant" || n == "fisheye" || n == "kannala_brandt" || n == "equi")
    return DistortionModel::kEquidistant;
  throw InputError(source, "unknown distortion_model '" + name + "' (supported: radial-tangential, equidistant)");
}

std::string toString(DistortionModel model) {
  return model == DistortionModel::kRadialTangential ? "radial-tangential" : "equidistant";
}

CameraModel::CameraModel(int width, int height, const Eigen::Vector4d& fu_fv_cu_cv, DistortionModel model,
                         const Eigen::Vector4d& distortion)
    : width_(width), height_(height), k_(fu_fv_cu_cv), model_(model), d_(distortion) {}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& x_n) const {
  const double x = x_n.x(), y = x_n.y();
  if (model_ == DistortionModel::kRadialTangential) {
    const double k1 = d_(0), k2 = d_(1), p1 = d_(2), p2 = d_(3);
    const double r2 = x * x + y * y;
    const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
    return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
            y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
  }
  // Equidistant (Kannala-Brandt): theta_d = theta (1 + k1 th^2 + k2 th^4 + k3 th^6 + k4 th^8).
  const double r = std::sqrt(x * x + y * y);
  if (r < 1e-12) return x_n;
  const double th = std::atan(r);
  const double th2 = th * th;
  const double thd = th * (1.0 + th2 * (d_(0) + th2 * (d_(1) + th2 * (d_(2) + th2 * d_(3)))));
  return x_n * (thd / r);
}

Eigen::Matrix2d CameraModel::distortJacobian(const Eigen::Vector2d& x_n) const {
  const double x = x_n.x(), y = x_n.y();
  Eigen::Matrix2d J;
  if (model_ == DistortionModel::kRadialTangential) {
    const double k1 = d_(0), k2 = d_(1), p1 = d_(2), p2 = d_(3);
    const double r2 = x * x + y * y;
    const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
    const double dradial_dr2 = k1 + 2.0 * k2 * r2;
    J(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * p1 * y + 6.0 * p2 * x;
    J(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    J(1, 0) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    J(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * p1 * y + 2.0 * p2 * x;
    return J;
  }
  const double r = std::sqrt(x * x + y * y);
  if (r < 1e-9) return Eigen::Matrix2d::Identity();
  const double th = std::atan(r);
  const double th2 = th * th;
  const double poly = 1.0 + th2 * (d_(0) + th2 * (d_(1) + th2 * (d_(2) + th2 * d_(3))));
  const double thd = th * poly;
  const double dthd_dth = 1.0 + th2 * (3.0 * d_(0) + th2 * (5.0 * d_(1) + th2 * (7.0 * d_(2) + th2 * 9.0 * d_(3))));
  const double dth_dr = 1.0 / (1.0 + r * r);
  const double s = thd / r;                                      // scale
  const double ds_dr = (dthd_dth * dth_dr * r - thd) / (r * r);  // d(scale)/dr
  J = s * Eigen::Matrix2d::Identity() + (ds_dr / r) * x_n * x_n.transpose();
  return J;
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& x_d) const {
  // Gauss-Newton on distort(x) = x_d; converges in a few steps for EuRoC-size
  // distortion. Starting from x_d is good because distortion is mild near the
  // centre and monotonic over the image.
  Eigen::Vector2d x = x_d;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d e = distort(x) - x_d;
    if (e.squaredNorm() < 1e-24) break;
    const Eigen::Matrix2d J = distortJacobian(x);
    const Eigen::Vector2d step = J.partialPivLu().solve(e);
    x -= step;
    if (step.squaredNorm() < 1e-26) break;
  }
  return x;
}

Eigen::Vector2d CameraModel::pixelToNormalized(const Eigen::Vector2d& uv_px) const {
  const Eigen::Vector2d x_d((uv_px.x() - k_(2)) / k_(0), (uv_px.y() - k_(3)) / k_(1));
  return undistort(x_d);
}

Eigen::Vector2d CameraModel::normalizedToPixel(const Eigen::Vector2d& x_n) const {
  const Eigen::Vector2d x_d = distort(x_n);
  return {k_(0) * x_d.x() + k_(2), k_(1) * x_d.y() + k_(3)};
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_C) const {
  if (!(p_C.z() > 1e-6)) return std::nullopt;
  return normalizedToPixel(p_C.head<2>() / p_C.z());
}

Eigen::Vector3d CameraModel::unproject(const Eigen::Vector2d& uv_px) const {
  const Eigen::Vector2d x = pixelToNormalized(uv_px);
  return {x.x(), x.y(), 1.0};
}

}  // namespace lmsckf

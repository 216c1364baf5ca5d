#include "track/stereo_geometry.h"

#include <cmath>

#include "common/math.h"

namespace lmsckf::track {

Eigen::Matrix3d essentialMatrix(const Eigen::Matrix3d& R_C1_C0, const Eigen::Vector3d& t_C1_C0) {
  return skew(t_C1_C0) * R_C1_C0;
}

double epipolarDistance(const Eigen::Matrix3d& E, const Eigen::Vector2d& x0, const Eigen::Vector2d& x1) {
  const Eigen::Vector3d l = E * x0.homogeneous();
  const double n = std::hypot(l.x(), l.y());
  if (n < 1e-15) return 0.0;
  return std::abs(x1.homogeneous().dot(l)) / n;
}

std::optional<double> triangulateDepth(const Eigen::Matrix3d& R_C1_C0, const Eigen::Vector3d& t_C1_C0,
                                       const Eigen::Vector2d& x0, const Eigen::Vector2d& x1) {
  const Eigen::Vector3d b1 = x1.homogeneous();
  const Eigen::Vector3d c = b1.cross(R_C1_C0 * x0.homogeneous());
  const Eigen::Vector3d e = b1.cross(t_C1_C0);
  const double cc = c.squaredNorm();
  if (cc < 1e-14) return std::nullopt;
  const double d = -c.dot(e) / cc;
  if (!std::isfinite(d)) return std::nullopt;
  return d;
}

}  // namespace lmsckf::track

#pragma once
// Two-view geometry of the calibrated stereo rig, p_C1 = R_C1_C0 p_C0 + t_C1_C0.
#include <Eigen/Core>
#include <optional>

namespace lmsckf::track {

/// E = [t]x R, so that x1^T E x0 = 0 for normalized homogeneous x0, x1.
Eigen::Matrix3d essentialMatrix(const Eigen::Matrix3d& R_C1_C0, const Eigen::Vector3d& t_C1_C0);

/// Distance of x1 (cam1, normalized) to the epipolar line E x0, in cam1
/// normalized units (multiply by cam1's focal length for pixels).
double epipolarDistance(const Eigen::Matrix3d& E, const Eigen::Vector2d& x0, const Eigen::Vector2d& x1);

/// Depth z in cam0 of the point seen at x0 (cam0) and x1 (cam1), least squares
/// on x1 x (R d x0 + t) = 0; nullopt when the rays are parallel.
std::optional<double> triangulateDepth(const Eigen::Matrix3d& R_C1_C0, const Eigen::Vector3d& t_C1_C0,
                                       const Eigen::Vector2d& x0, const Eigen::Vector2d& x1);

}  // namespace lmsckf::track

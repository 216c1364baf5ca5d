#pragma once
// Gyro-aided two-point RANSAC (Troiani et al. 2014, as in S-MSCKF's
// image_processor twoPointRansac): with the inter-frame rotation known from
// the gyro, the epipolar constraint x_cur^T [t]x R x_prev = 0 is linear in the
// translation direction t, a_i . t = 0 with a_i = (R x_prev) x x_cur, so two
// correspondences fix t = a_i x a_j.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

namespace lmsckf::track {

/// Options of the two-point RANSAC (thresholds in normalized image units: px / focal length).
struct TwoPointRansacOptions {
  double threshold_norm = 2.0 / 450.0;      ///< distance to the epipolar line, normalized units
  double static_motion_norm = 0.5 / 450.0;  ///< median displacement below which the camera is "not translating"
  int max_iterations = 100;
  double confidence = 0.995;
};

/// Inliers and the translation direction of one two-point RANSAC run.
struct TwoPointRansacResult {
  std::vector<uint8_t> inlier;                      ///< one per correspondence
  Eigen::Vector3d t_dir = Eigen::Vector3d::Zero();  ///< translation direction (unit; zero when static)
  bool static_motion = false;                       ///< classified by displacement alone
  int inliers = 0;
};

/// x_prev, x_cur: normalized undistorted coordinates of the same features in
/// the previous and current image of one camera; R_cur_prev rotates bearings
/// of the previous camera frame into the current one.
TwoPointRansacResult twoPointRansac(const std::vector<Eigen::Vector2d>& x_prev,
                                    const std::vector<Eigen::Vector2d>& x_cur, const Eigen::Matrix3d& R_cur_prev,
                                    const TwoPointRansacOptions& options, std::mt19937& rng);

}  // namespace lmsckf::track

#pragma once
// The temporal epipolar test of one camera (cam0 for the tracks, cam1 for
// their right observations): gyro-aided two-point RANSAC (two_point_ransac.h);
// without a rotation prior, and unless the camera did not translate, a
// fundamental-matrix RANSAC instead.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "track/tracker_config.h"
#include "track/two_point_ransac.h"

namespace lmsckf::track {

/// The two-point RANSAC options for a camera of focal length focal_px (pixel
/// thresholds converted to normalized units).
TwoPointRansacOptions twoPointOptions(const RansacConfig& config, double focal_px);

/// Inlier flags, one per pair: x_prev, x_cur are normalized undistorted
/// coordinates of the same features in the previous and current image;
/// R_cur_prev is the gyro rotation (identity, with has_prior = false, without
/// one). Fewer than three pairs: all inliers (nothing to test). The fallback
/// works on pixels of a pinhole of focal_px and needs eight pairs.
std::vector<uint8_t> temporalInliers(const std::vector<Eigen::Vector2d>& x_prev,
                                     const std::vector<Eigen::Vector2d>& x_cur, const Eigen::Matrix3d& R_cur_prev,
                                     bool has_prior, double focal_px, const RansacConfig& config, std::mt19937& rng);

}  // namespace lmsckf::track

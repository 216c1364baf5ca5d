#include "track/temporal_ransac.h"

#include <opencv2/calib3d.hpp>

#include "track/track.h"

namespace lmsckf::track {

TwoPointRansacOptions twoPointOptions(const RansacConfig& config, double focal_px) {
  TwoPointRansacOptions o;
  o.threshold_norm = config.threshold_px / focal_px;
  o.static_motion_norm = config.static_motion_px / focal_px;
  o.max_iterations = config.max_iterations;
  o.confidence = config.confidence;
  return o;
}

std::vector<uint8_t> temporalInliers(const std::vector<Eigen::Vector2d>& x_prev,
                                     const std::vector<Eigen::Vector2d>& x_cur, const Eigen::Matrix3d& R_cur_prev,
                                     bool has_prior, double focal_px, const RansacConfig& config, std::mt19937& rng) {
  std::vector<uint8_t> inlier(x_prev.size(), 1);
  if (x_prev.size() < 3) return inlier;
  TwoPointRansacResult r = twoPointRansac(x_prev, x_cur, R_cur_prev, twoPointOptions(config, focal_px), rng);
  if (has_prior || r.static_motion) return std::move(r.inlier);
  // No rotation prior and the camera moved: the rotation is unknown.
  if (x_prev.size() < 8) return inlier;
  std::vector<cv::Point2f> a(x_prev.size()), b(x_prev.size());
  for (size_t k = 0; k < x_prev.size(); ++k) {
    a[k] = toCv(x_prev[k] * focal_px);
    b[k] = toCv(x_cur[k] * focal_px);
  }
  cv::Mat mask;
  const cv::Mat F = cv::findFundamentalMat(a, b, cv::FM_RANSAC, config.threshold_px, 0.99, mask);
  if (F.empty() || mask.empty()) return inlier;
  for (size_t i = 0; i < a.size(); ++i) inlier[i] = mask.at<uchar>(int(i)) != 0;
  return inlier;
}

}  // namespace lmsckf::track

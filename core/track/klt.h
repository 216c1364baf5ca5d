#pragma once
// Pyramidal Lucas-Kanade (cv::calcOpticalFlowPyrLK) on prebuilt pyramids,
// with the tracker's window, termination criteria and minimum eigenvalue:
// every KLT call of the tracker goes through here.
#include <opencv2/core.hpp>
#include <vector>

#include "track/tracker_config.h"

namespace lmsckf::track {

/// The tracker's one KLT (copies window, criteria, levels and min eigenvalue from the config); stateless
/// between calls, so one instance may serve several phases. Not thread-safe (OpenCV scratch).
class Klt {
 public:
  explicit Klt(const TrackerConfig& config);

  /// Pyramid of a mono8 image for this KLT (pyramid_levels levels, reflected
  /// border). cam0 needs derivatives (it is a KLT source); a pure target does not.
  void buildPyramid(const cv::Mat& img, std::vector<cv::Mat>& pyr, bool with_derivatives) const;

  /// Tracks from_px (pixels of pyramid `from`) into pyramid `to`, starting from
  /// the seeds in to_px (overwritten with the results), on max_level + 1
  /// levels: levels >= 1 stop at klt_coarse_epsilon, level 0 at klt_epsilon.
  /// status[i] != 0 when point i converged on level 0.
  void track(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to, const std::vector<cv::Point2f>& from_px,
             std::vector<cv::Point2f>& to_px, std::vector<uchar>& status, int max_level) const;

  /// The image of pyramid level `level` (0 = full resolution) of a pyramid built by buildPyramid.
  static const cv::Mat& level(const std::vector<cv::Mat>& pyr, int level);

  /// The whole pyramid: for seeds that may be several pixels off.
  int fullLevels() const { return levels_; }
  /// One level: for seeds within a pixel or two (a back-track, a known depth).
  int refineLevels() const { return std::min(1, levels_); }

 private:
  cv::Size win_;
  cv::TermCriteria term_;         ///< level 0
  cv::TermCriteria coarse_term_;  ///< levels 1 and up
  int levels_;
  double min_eig_;
};

}  // namespace lmsckf::track

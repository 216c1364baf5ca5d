#include "track/klt.h"

#include <opencv2/video/tracking.hpp>

namespace lmsckf::track {

Klt::Klt(const TrackerConfig& c)
    : win_(c.klt_window_px, c.klt_window_px),
      term_(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, c.klt_max_iterations, c.klt_epsilon),
      levels_(c.pyramid_levels),
      min_eig_(c.klt_min_eig) {}

void Klt::buildPyramid(const cv::Mat& img, std::vector<cv::Mat>& pyr, bool with_derivatives) const {
  cv::buildOpticalFlowPyramid(img, pyr, win_, levels_, with_derivatives, cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT,
                              true);
}

void Klt::track(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to,
                const std::vector<cv::Point2f>& from_px, std::vector<cv::Point2f>& to_px, std::vector<uchar>& status,
                int max_level) const {
  // No error output: OpenCV then skips the extra pass over every window at level 0.
  cv::calcOpticalFlowPyrLK(from, to, from_px, to_px, status, cv::noArray(), win_, max_level, term_,
                           cv::OPTFLOW_USE_INITIAL_FLOW, min_eig_);
}

}  // namespace lmsckf::track

#include "track/klt.h"

#include <algorithm>
#include <opencv2/video/tracking.hpp>

namespace lmsckf::track {

namespace {

/// Mats per level of a cv::buildOpticalFlowPyramid result: 2 with derivatives.
size_t matsPerLevel(const std::vector<cv::Mat>& pyr) {
  return pyr.size() >= 2 && pyr[1].type() == CV_16SC2 ? 2 : 1;
}

}  // namespace

Klt::Klt(const TrackerConfig& c)
    : win_(c.klt_window_px, c.klt_window_px),
      term_(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, c.klt_max_iterations, c.klt_epsilon),
      coarse_term_(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, c.klt_max_iterations, c.klt_coarse_epsilon),
      levels_(c.pyramid_levels),
      min_eig_(c.klt_min_eig) {}

const cv::Mat& Klt::level(const std::vector<cv::Mat>& pyr, int level) {
  return pyr.at(size_t(level) * matsPerLevel(pyr));
}

void Klt::buildPyramid(const cv::Mat& img, std::vector<cv::Mat>& pyr, bool with_derivatives) const {
  cv::buildOpticalFlowPyramid(img, pyr, win_, levels_, with_derivatives, cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT,
                              true);
}

void Klt::track(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to,
                const std::vector<cv::Point2f>& from_px, std::vector<cv::Point2f>& to_px, std::vector<uchar>& status,
                int max_level) const {
  // No error output: OpenCV then skips the extra pass over every window at level 0.
  const size_t from_step = matsPerLevel(from), to_step = matsPerLevel(to);
  // A small image has fewer levels than asked for (OpenCV stops at the window size).
  max_level = std::min({max_level, int(from.size() / from_step) - 1, int(to.size() / to_step) - 1});
  if (max_level > 0 && !from_px.empty()) {
    // Levels 1..max_level first, on the pyramids without their level 0 and in
    // that level's pixels (OpenCV scales by powers of two, exactly), stopping
    // at the coarse epsilon; then level 0 from there. With equal criteria this
    // is exactly OpenCV's own pyramid loop: a failure on a coarse level only
    // counts on level 0 there too.
    const std::vector<cv::Mat> from_coarse(from.begin() + long(from_step), from.end());
    const std::vector<cv::Mat> to_coarse(to.begin() + long(to_step), to.end());
    std::vector<cv::Point2f> from_half(from_px.size());
    for (size_t i = 0; i < from_px.size(); ++i) {
      from_half[i] = from_px[i] * 0.5f;
      to_px[i] *= 0.5f;
    }
    cv::calcOpticalFlowPyrLK(from_coarse, to_coarse, from_half, to_px, status, cv::noArray(), win_, max_level - 1,
                             coarse_term_, cv::OPTFLOW_USE_INITIAL_FLOW, min_eig_);
    for (cv::Point2f& p : to_px) p *= 2.0f;
  }
  cv::calcOpticalFlowPyrLK(from, to, from_px, to_px, status, cv::noArray(), win_, 0, term_,
                           cv::OPTFLOW_USE_INITIAL_FLOW, min_eig_);
}

}  // namespace lmsckf::track

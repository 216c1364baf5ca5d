#pragma once
// Draws tracks for a person to look at: left image with each track's recent
// trail (colour by age), right image with the stereo matches, side by side.
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "common/feature_frame.h"
#include "common/types.h"

namespace lmsckf::track {

class TrackDrawer {
 public:
  explicit TrackDrawer(int trail_length = 10) : trail_length_(trail_length) {}
  /// BGR image: [cam0 | cam1] (cam1 grey box when missing), with a caption.
  cv::Mat draw(const StereoImages& images, const FeatureFrame& frame, const std::string& caption);

 private:
  int trail_length_;
  std::map<uint64_t, std::vector<cv::Point2f>> trails_;
};

}  // namespace lmsckf::track

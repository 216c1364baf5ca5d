#pragma once
// Tracker -> backend: the stereo feature tracks of one frame.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lmsckf {

/// One feature seen in the stereo frame. Normalized coordinates are
/// undistorted (x/z, y/z) in each camera's own frame.
struct FeatureObservation {
  uint64_t id = 0;                                     ///< unique for the lifetime of the track
  uint32_t age = 0;                                    ///< frames this track has been seen (1 = new)
  Eigen::Vector2d xy0_norm = Eigen::Vector2d::Zero();  ///< cam0, normalized
  Eigen::Vector2d uv0_px = Eigen::Vector2d::Zero();    ///< cam0, pixels (distorted image)
  bool has_cam1 = false;                               ///< stereo match found
  Eigen::Vector2d xy1_norm = Eigen::Vector2d::Zero();  ///< cam1, normalized
  Eigen::Vector2d uv1_px = Eigen::Vector2d::Zero();    ///< cam1, pixels
};

/// The tracker's output for one stereo frame: every track seen in it.
struct FeatureFrame {
  int64_t t_ns = 0;                          ///< stamp of the stereo images (cam0), ns
  std::vector<FeatureObservation> features;  ///< one per track seen in this frame
};

}  // namespace lmsckf

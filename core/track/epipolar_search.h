#pragma once
// A new feature's first stereo match found by a 1-D search along its epipolar
// curve in cam1 (cam0 and cam1 are not rectified: the curve is the projection
// of the cam0 ray through the stereo extrinsics and cam1's distortion), on a
// coarse pyramid level. KLT from a seed at infinity or at a guessed depth must
// travel the whole disparity through every pyramid level; in an enhanced dark
// frame its SSD descent follows the noise (blurred, so it survives to the
// coarse levels) and ends off the line or on other structure. The search
// instead takes the ZNCC maximum over all depths, on a level where the
// enhancer's low-pass noise is close to white, and hands KLT a seed within a
// pixel or two of the match.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "dataset/camera_model.h"
#include "track/patch_ncc.h"
#include "track/tracker_config.h"

namespace lmsckf::track {

/// One search result, positions in level-0 pixels of cam1.
struct EpipolarMatch {
  bool found = false;  ///< false: the curve has no sample inside cam1's level image
  cv::Point2f uv1;     ///< ZNCC maximum along the curve (parabolic sub-sample)
  double zncc = 0.0;   ///< at the best sample
  double var_a = 0.0;  ///< cam0 patch variance at the search level (grey levels^2)
  double var_b = 0.0;  ///< cam1 patch variance at the best sample
};

/// Searches cam1's epipolar curve of a cam0 bearing; copies the model and the
/// extrinsics (p_C1 = R_C1_C0 p_C0 + t_C1_C0). Not thread-safe (scratch buffers).
class EpipolarSearch {
 public:
  EpipolarSearch(const CameraModel& cam1, const Eigen::Matrix3d& R_C1_C0, const Eigen::Vector3d& t_C1_C0,
                 const StereoSearchConfig& config);

  /// img0_level / img1_level: cam0 / cam1 at pyramid level config.level
  /// (mono8); uv0: the corner in level-0 pixels, xy0 its normalized bearing.
  /// Samples the curve from infinity to config.min_depth_m one level pixel apart.
  EpipolarMatch search(const cv::Mat& img0_level, const cv::Mat& img1_level, const cv::Point2f& uv0,
                       const Eigen::Vector2d& xy0);

 private:
  CameraModel cam1_;
  Eigen::Matrix3d R_C1_C0_;
  Eigen::Vector3d t_C1_C0_;
  StereoSearchConfig config_;
  std::vector<float> patch_a_, patches_;  ///< cam0 patch; cam1 patches, one per curve sample
  std::vector<int> valid_;                ///< samples whose patch fits in cam1's level image
  ZnccTemplate template_;
  std::vector<double> zncc_, var_b_;
  std::vector<cv::Point2f> uv_;
};

}  // namespace lmsckf::track

#pragma once
// One live feature track of the stereo tracker: what the phases (phase_*.h)
// read and update frame after frame.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "track/patch_align.h"

namespace lmsckf::track {

/// The cam0 patch (KLT window) where a track was born: the reference of the
/// birth appearance test (birth_min_zncc) and of the birth alignment.
struct BirthPatch {
  std::vector<float> values;  ///< (2r+1)^2 grey values, row-major (r = patch_window_px / 2)
  double noise_var = 0.0;     ///< noise variance of the sampled values (grey levels^2)
  bool has_align = false;     ///< `align` usable (textured, not an edge)
  AlignTemplate align;        ///< for birth_align
};

/// One feature: its cam0 position, its cam1 match of this frame (if any) and
/// its depth. A track with id 0 is a candidate born this frame (an id is given
/// only once it survives the stereo phase).
struct Track {
  uint64_t id = 0;
  uint32_t age = 0;                               ///< frames observed, 1 at birth
  cv::Point2f uv0;                                ///< cam0 pixel (distorted)
  Eigen::Vector2d xy0 = Eigen::Vector2d::Zero();  ///< cam0 normalized, undistorted
  bool has_cam1 = false;                          ///< uv1 / xy1 valid this frame
  cv::Point2f uv1;                                ///< cam1 pixel (distorted)
  Eigen::Vector2d xy1 = Eigen::Vector2d::Zero();  ///< cam1 normalized, undistorted
  double depth_m = 0.0;                           ///< cam0 depth from the last stereo match, 0 = unknown
  /// Shared, immutable: copies of the track across frames share one patch.
  std::shared_ptr<const BirthPatch> birth_patch;
};

/// OpenCV -> Eigen pixel position (px).
inline Eigen::Vector2d toEigen(const cv::Point2f& p) {
  return Eigen::Vector2d(p.x, p.y);
}
/// Eigen -> OpenCV pixel position (px, rounded to float).
inline cv::Point2f toCv(const Eigen::Vector2d& p) {
  return cv::Point2f(float(p.x()), float(p.y()));
}

/// True when p is finite and at least `border` px inside img.
inline bool inImage(const cv::Point2f& p, const cv::Mat& img, int border) {
  return p.x >= border && p.y >= border && p.x <= img.cols - 1 - border && p.y <= img.rows - 1 - border &&
         std::isfinite(p.x) && std::isfinite(p.y);
}

}  // namespace lmsckf::track

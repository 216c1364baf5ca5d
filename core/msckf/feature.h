#pragma once
// The backend's map of feature tracks: per track id, the stereo observation
// in each clone (frame stamp) that saw it.
#include <Eigen/Core>
#include <cstdint>
#include <map>

namespace lmsckf::msckf {

/// Undistorted normalized coordinates in cam0 and (when matched) cam1.
struct StereoObservation {
  Eigen::Vector2d xy0 = Eigen::Vector2d::Zero();
  bool has_cam1 = false;
  Eigen::Vector2d xy1 = Eigen::Vector2d::Zero();
  int rows() const { return has_cam1 ? 4 : 2; }
};

/// One feature track: its observations by clone stamp and, once triangulated, its world position p_G (m).
struct Feature {
  uint64_t id = 0;
  std::map<int64_t, StereoObservation> observations;  ///< clone stamp -> observation
  bool initialized = false;                           ///< p_G holds a triangulated position
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();
};

using FeatureMap = std::map<uint64_t, Feature>;

}  // namespace lmsckf::msckf

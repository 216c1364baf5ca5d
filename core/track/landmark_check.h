#pragma once
// Multi-frame geometric consistency of stereo tracks (the "landmark check").
//
// Why: the tracker's other tests look at one or two frames (epipolar line,
// two-point RANSAC, ZNCC). A corner where a foreground edge crosses the
// background (a T-junction at an occlusion boundary) is a different 3D point
// in each view: its stereo match is photometrically good and on the epipolar
// line but gives a wrong depth, and it slides as the camera moves, each
// frame-to-frame step small enough to pass. Over several frames it cannot stay
// consistent with any one 3D point, which is what this check tests.
//
// How: each stereo track's triangulated point is kept as a landmark in a local
// odometry frame O (cam0 at the first frame). Every frame the cam0 pose T_O_C
// is estimated from the landmarks (Gauss-Newton on the cam0 and cam1
// reprojection errors in pixels, Huber-weighted, started from the gyro
// rotation, which also enters as a prior); an observation that does not
// reproject within a gate is inconsistent with the point it claims to be.
// Consistent stereo observations are fused into their landmark (inverse
// depth-variance weights), so the landmark gets better as the track ages.
//
// A stereo VO in miniature, but only a test: the pose is never published, and
// when it cannot be trusted (too few landmarks, a large median residual) the
// check passes everything and starts a fresh map from the current frame.
#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace lmsckf::track {

/// Gates of the landmark check, in px (the `landmark_check:` sub-map of the tracker config).
struct LandmarkCheckOptions {
  double gate_cam0_px = 1.0;  ///< cam0 reprojection error above which a track is inconsistent
  /// cam1 reprojection error along the epipolar line (the disparity error)
  /// above which the cam1 observation is inconsistent; the error across the
  /// line is the tracker's epipolar test.
  double gate_cam1_px = 1.5;
  int min_landmarks = 12;  ///< fewer landmarks in view: no pose, no test
  double huber_px = 1.0;
  /// Pose trusted only when the median cam0 residual of the landmarks is below this.
  double max_median_residual_px = 1.0;
  double disparity_sigma_px = 0.3;  ///< stereo noise, for the fusion weights
  int iterations = 6;
  /// Gyro rotation prior between frames (rad, 1 sigma); without a prior the
  /// rotation is only weakly tied to the previous one.
  double rotation_prior_sigma_rad = 0.002;
  double rotation_no_prior_sigma_rad = 0.1;
};

/// One track's observation in the current frame (normalized coordinates).
struct LandmarkObservation {
  uint64_t id = 0;
  Eigen::Vector2d xy0 = Eigen::Vector2d::Zero();
  bool has_cam1 = false;
  Eigen::Vector2d xy1 = Eigen::Vector2d::Zero();
  double depth_m = 0.0;  ///< cam0 depth from this frame's stereo; 0 = none (or too far to tell)
};

/// What the check says of one observation (residuals in px; -1 = not computed).
struct LandmarkVerdict {
  bool checked = false;  ///< the track had a landmark and the pose was trusted
  bool cam0_consistent = true;
  bool cam1_consistent = true;
  double residual_cam0_px = -1.0;        ///< -1 when not checked
  double residual_cam1_px = -1.0;        ///< -1 when not checked or no cam1 observation
  double residual_cam1_along_px = -1.0;  ///< its component along the epipolar line
  double predicted_depth_m = 0.0;        ///< the landmark's depth in the current cam0; 0 = no landmark
};

/// The check of one frame: a verdict per observation and whether the frame's pose was trusted.
struct LandmarkCheckResult {
  std::vector<LandmarkVerdict> verdicts;  ///< one per observation, same order
  bool pose_trusted = false;
  int landmarks_used = 0;  ///< landmarks in view that entered the pose estimate
  double median_residual_px = -1.0;
};

/// Owns the landmarks of live stereo tracks (m, in the local frame O = cam0 at the first frame of the map) and checks
/// the observations of each frame against them through a robust cam0 pose. Not thread-safe.
class LandmarkCheck {
 public:
  /// p_C1 = R_C1_C0 p_C0 + t_C1_C0; f0_px, f1_px convert normalized residuals to pixels.
  LandmarkCheck(const Eigen::Matrix3d& R_C1_C0, const Eigen::Vector3d& t_C1_C0, double f0_px, double f1_px,
                const LandmarkCheckOptions& options);

  /// Checks this frame's observations and updates the landmarks: consistent
  /// stereo observations are fused, new tracks with a depth get a landmark,
  /// landmarks of tracks not observed (or found inconsistent in cam0) are
  /// forgotten. R_Ccur_Cprev: cam0 rotation from the gyro (identity and
  /// has_rotation_prior = false without one).
  LandmarkCheckResult process(const Eigen::Matrix3d& R_Ccur_Cprev, bool has_rotation_prior,
                              const std::vector<LandmarkObservation>& observations);

  void reset();
  size_t landmarks() const { return landmarks_.size(); }

 private:
  struct Landmark {
    Eigen::Vector3d p_O = Eigen::Vector3d::Zero();
    double weight = 0.0;  ///< sum of 1 / depth variance of the fused measurements
  };
  /// Gauss-Newton on the pose; returns the landmarks used.
  int estimatePose(const Eigen::Matrix3d& R_prior, double prior_sigma_rad,
                   const std::vector<LandmarkObservation>& observations);
  void fuse(Landmark& l, const LandmarkObservation& o, bool fresh) const;

  Eigen::Matrix3d R_C1_C0_;
  Eigen::Vector3d t_C1_C0_;
  double f0_, f1_;
  LandmarkCheckOptions options_;

  bool has_pose_ = false;
  Eigen::Matrix3d R_O_C_ = Eigen::Matrix3d::Identity();  ///< current cam0 orientation in O
  Eigen::Vector3d p_O_C_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_O_ = Eigen::Vector3d::Zero();  ///< last inter-frame translation (constant-velocity start)
  std::unordered_map<uint64_t, Landmark> landmarks_;
};

}  // namespace lmsckf::track

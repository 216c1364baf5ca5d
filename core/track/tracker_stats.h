#pragma once
// Per-frame statistics of the stereo tracker: what was detected, tracked,
// matched, and which test removed what. Extra output beside the FeatureFrame
// contract (core/common/feature_frame.h).
#include <cstdint>
#include <string>

namespace lmsckf::track {

/// Counters and timings of one tracked frame (the tracker's stats CSV has one row of these per frame).
struct TrackerStats {
  int64_t t_ns = 0;
  uint64_t frame_index = 0;  ///< 0 for the first frame

  // Inputs / prior
  bool has_cam1 = false;            ///< right image present
  bool prior_used = false;          ///< gyro rotation seeded KLT and RANSAC
  bool imu_gap = false;             ///< IMU did not cover the frame interval (no prior)
  double prior_rotation_deg = 0.0;  ///< angle of the gyro-predicted inter-frame rotation

  // Temporal tracking (cam0, previous -> current)
  int tracks_in = 0;  ///< live tracks from the previous frame
  int tracked = 0;    ///< survived every temporal test
  int lost_klt = 0;   ///< KLT did not converge or left the image
  int rejected_forward_backward = 0;
  int rejected_ransac_cam0 = 0;
  int rejected_zncc_temporal = 0;            ///< patch unlike the previous one or the one at birth
  int rejected_birth_drift = 0;              ///< aligned to its birth patch more than birth_max_drift_px away
  double birth_drift_px_median = -1.0;       ///< |aligned - tracked| over aligned tracks, -1 if none
  bool gain_compensated = false;             ///< previous image rescaled to this frame's mean grey
  int rejected_ransac_cam1 = 0;              ///< cam1 observation dropped (track kept mono)
  int pruned_grid = 0;                       ///< removed to keep the per-cell budget / max_features
  int expired_age = 0;                       ///< reached max_track_age
  double prediction_error_px_median = -1.0;  ///< |gyro-predicted - tracked| cam0, -1 if none

  // Detection
  int detected = 0;            ///< new corners accepted as candidates
  int new_features = 0;        ///< candidates that became tracks
  int rejected_noisy_new = 0;  ///< candidates whose patch is mostly noise (new_min_signal_share)

  // Stereo (cam0 -> cam1, all features of this frame)
  int stereo_attempted = 0;
  int stereo_matched = 0;
  int stereo_lost_klt = 0;
  int rejected_epipolar = 0;
  int rejected_depth = 0;        ///< behind the camera / too close
  int rejected_ambiguous = 0;    ///< new feature whose near-seeded match landed elsewhere
  int rejected_zncc_stereo = 0;  ///< cam1 patch unlike the cam0 patch
  /// New feature's first match whose derivatives along the epipolar line do not correlate
  /// (stereo_new_min_gradient_zncc).
  int rejected_gradient_stereo = 0;
  /// New feature whose epipolar search (stereo_search) found no match passing its ZNCC test, or whose KLT
  /// refinement left the search's sample.
  int rejected_stereo_search = 0;
  double stereo_epipolar_px_median = -1.0;  ///< over accepted matches, -1 if none

  // Landmark check (multi-frame consistency, landmark_check.h)
  bool landmark_pose_trusted = false;         ///< the check ran this frame
  int landmark_count = 0;                     ///< landmarks in view used for the pose
  double landmark_residual_px_median = -1.0;  ///< cam0 reprojection error of the landmarks, -1 if none
  int rejected_landmark_cam0 = 0;             ///< tracks ended: inconsistent with their landmark in cam0
  int rejected_landmark_cam1 = 0;             ///< cam1 observations dropped: inconsistent with the landmark

  // Image noise (grey levels, noiseSigmaGrey), for the noise-aware ZNCC tests and the
  // noise-relative FAST threshold (cam0); 0 when not estimated
  double noise_sigma_cam0 = 0.0, noise_sigma_cam1 = 0.0;
  /// Noise sigma of a patch as the ZNCC tests saw it (zncc_noise_from_stereo; grey levels), 0 when not measured
  double noise_sigma_patch = 0.0;

  // Output
  int features_out = 0;
  int features_out_stereo = 0;
  double time_ms = 0.0;  ///< wall time of track()
  // Wall time per phase (ms): pyramids, temporal KLT + checks, detection, stereo,
  // landmark check.
  double time_pyramid_ms = 0.0, time_temporal_ms = 0.0, time_detect_ms = 0.0, time_stereo_ms = 0.0,
         time_landmark_ms = 0.0;

  /// CSV header / row (tools, tests).
  static std::string csvHeader();
  std::string csvRow() const;
};

}  // namespace lmsckf::track

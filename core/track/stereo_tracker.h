#pragma once
// Stereo feature tracker: FAST + pyramidal KLT, gyro-aided, with stereo and
// temporal outlier rejection. The functional model is S-MSCKF's
// image_processor (Sun et al. 2018); the structure is a plain class fed plain
// structs (no I/O, no threads).
//
// Per stereo frame, track() builds a FrameContext (frame_context.h) and runs
// the phases in order, each in its own file:
//  0. pyramids of both images (klt.h; reused by every KLT call of the frame
//     and, for cam0, by the next frame), the image noise
//     (common/image_noise.h) and the mean grey;
//  1. TemporalPhase (phase_temporal.h): gyro prior, KLT previous -> current
//     cam0, forward-backward check, two-point RANSAC, appearance tests;
//  2. BirthPhase (phase_birth.h): grid pruning (longest tracks kept), FAST in
//     cells lacking features;
//  3. StereoPhase (phase_stereo.h): left -> right KLT, epipolar, depth and
//     ZNCC tests, two-point RANSAC on cam1; ids for the surviving candidates;
//  4. LandmarkPhase (phase_landmarks.h): every stereo track must stay
//     consistent with one 3D point under a pose estimated from all of them.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "common/feature_frame.h"
#include "common/gyro_bias_estimate.h"
#include "common/types.h"
#include "dataset/calibration.h"
#include "track/frame_context.h"
#include "track/gyro_integrator.h"
#include "track/klt.h"
#include "track/phase_birth.h"
#include "track/phase_landmarks.h"
#include "track/phase_stereo.h"
#include "track/phase_temporal.h"
#include "track/tracker_config.h"
#include "track/tracker_stats.h"

namespace lmsckf::track {

/// The feature tracker: one call of track() per stereo pair in time order, runs the four phases and returns
/// the FeatureFrame (normalized, undistorted coordinates). Owns its phases and tracks; not thread-safe.
class StereoTracker {
 public:
  /// Copies calibration and config. Throws ConfigError for an invalid config,
  /// InputError("calibration", ...) for an unusable calibration (zero image
  /// size or focal length).
  StereoTracker(const StereoCalibration& calibration, const TrackerConfig& config);

  /// IMU samples in time order (raw gyro, or already bias-compensated).
  void addImu(const ImuSample& sample);
  /// Gyro bias (rad/s, IMU frame) subtracted from every later integration
  /// (only when valid).
  void setGyroBias(const GyroBiasEstimate& bias);

  /// Tracks one stereo frame. cam1 may be empty (mono continuation: tracks
  /// keep going in cam0 with has_cam1 = false). Throws InputError for images
  /// of the wrong type/size or a stamp not after the previous frame's.
  FeatureFrame track(const StereoImages& images);

  /// Statistics of the last track() call.
  const TrackerStats& lastStats() const { return stats_; }
  const TrackerConfig& config() const { return config_; }
  const StereoCalibration& calibration() const { return calib_; }

  /// Forgets every track (the next frame starts afresh, ids keep increasing).
  void reset();

 private:
  void checkImage(const cv::Mat& img, const CameraModel& model, const char* which, int64_t t_ns) const;
  /// Mean grey on a sparse grid (the gain estimate of klt_gain_compensation).
  static double meanGrey(const cv::Mat& img);

  StereoCalibration calib_;
  TrackerConfig config_;
  GyroIntegrator gyro_;
  Klt klt_;
  TemporalPhase temporal_;
  BirthPhase birth_;
  StereoPhase stereo_;
  std::optional<LandmarkPhase> landmarks_;  ///< when config.landmark_check.enabled

  PreviousFrame prev_;
  uint64_t next_id_ = 1;
  uint64_t frame_index_ = 0;
  std::vector<cv::Mat> pyr0_, pyr1_;  ///< this frame's pyramids (pyr0_ swaps with prev_.pyr0)
  TrackerStats stats_;
  /// Drives both RANSACs (cam0 in the temporal phase, cam1 in the stereo
  /// phase); seeded with config.ransac.seed.
  std::mt19937 rng_;
};

}  // namespace lmsckf::track

#pragma once
// The data that flows between the tracker's phases (stereo_tracker.h):
// PreviousFrame is what the tracker keeps of the last frame; FrameContext is
// one stereo frame, created by StereoTracker::track() and passed in order
// through
//   TemporalPhase (phase_temporal.h)   writes prior, tracks (age >= 2)
//   BirthPhase    (phase_birth.h)      prunes tracks, appends candidates (id 0)
//   StereoPhase   (phase_stereo.h)     reads prior; sets cam1 matches, drops
//                                      unmatched candidates, writes unmatched_new
//                                      and (zncc_noise_from_stereo) patch_noise_var
//   LandmarkPhase (phase_landmarks.h)  reads prior; ends or demotes inconsistent tracks
// Every phase adds its counts to `stats`. Nothing else passes between them.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "common/types.h"
#include "track/track.h"
#include "track/tracker_stats.h"

namespace lmsckf::track {

/// Gyro rotation between the previous and the current frame, per camera.
struct RotationPrior {
  bool valid = false;  ///< the IMU covered the frame interval; false: both rotations are identity
  /// Rotates bearings of the previous camera frame into the current one.
  Eigen::Matrix3d R_C0cur_C0prev = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_C1cur_C1prev = Eigen::Matrix3d::Identity();
};

/// What the tracker keeps of the previous frame; read by the temporal phase.
struct PreviousFrame {
  bool valid = false;  ///< false before the first frame and after reset()
  int64_t t_ns = 0;
  std::vector<cv::Mat> pyr0;     ///< cam0 pyramid with derivatives (KLT source)
  double mean_grey0 = 0.0;       ///< sparse mean grey of cam0 (klt_gain_compensation)
  double noise_var0 = 0.0;       ///< cam0 image noise variance (grey levels^2; 0 when zncc_noise_aware is off)
  double patch_noise_var = 0.0;  ///< FrameContext::patch_noise_var of that frame
  std::vector<Track> tracks;     ///< the tracks output by that frame
};

/// One stereo frame on its way through the phases.
struct FrameContext {
  FrameContext(const StereoImages& images, uint64_t frame_index_, const std::vector<cv::Mat>& pyr0_,
               const std::vector<cv::Mat>& pyr1_)
      : t_ns(images.t_ns),
        frame_index(frame_index_),
        has_cam1(images.hasCam1()),
        image0(images.cam0),
        pyr0(pyr0_),
        pyr1(pyr1_) {}

  int64_t t_ns = 0;
  uint64_t frame_index = 0;  ///< 0 for the first frame after construction
  bool has_cam1 = false;     ///< a right image this frame (pyr1 valid)
  cv::Mat image0;            ///< the cam0 image (shared header, mono8)
  /// Pyramids (cv::buildOpticalFlowPyramid; cam0 with derivatives), owned by the tracker.
  const std::vector<cv::Mat>& pyr0;
  const std::vector<cv::Mat>& pyr1;
  double mean_grey0 = 0.0;  ///< sparse mean grey of cam0 (0 when klt_gain_compensation is off)
  /// Image noise variances (grey levels^2; 0 when zncc_noise_aware is off).
  double noise_var0 = 0.0, noise_var1 = 0.0;
  /// cam0 noise sigma (grey levels) for the noise-relative FAST threshold; 0
  /// when neither zncc_noise_aware nor fast_noise_factor asks for it.
  double noise_sigma0 = 0.0;
  /// Noise variance of a patch as the ZNCC tests see it (grey levels^2;
  /// zncc_noise_from_stereo): the previous frame's estimate until the stereo
  /// phase measures this frame's from its established matches; 0 = unknown.
  double patch_noise_var = 0.0;

  RotationPrior prior;        ///< from TemporalPhase::rotationPrior; invalid on a first frame
  std::vector<Track> tracks;  ///< the working set, phase after phase
  /// cam0 pixels of this frame's candidates that found no stereo match
  /// (StereoPhase): the birth phase blocks these spots for a few frames.
  std::vector<cv::Point2f> unmatched_new;
  TrackerStats stats;
};

}  // namespace lmsckf::track

#pragma once
// Phase 2 of StereoTracker::track(): birth of new tracks in cam0.
//  - prune(): max_track_age, then the per-cell budget and max_features (the
//    longest tracks stay, S-MSCKF pruneGridFeatures);
//  - detect(): FAST in the grid cells lacking tracks (grid_detector.h), away
//    from live tracks and from blocked spots; each corner becomes a candidate
//    (id 0) with its birth patch (FAST threshold fixed or relative to the
//    measured noise, fast_noise_factor), unless the patch is mostly noise
//    (new_min_signal_share);
//  - alignTemplates(): the birth alignment templates of the candidates that
//    survived the stereo phase (built only for those: most dark-frame
//    candidates find no stereo match);
//  - block(): spots of candidates that found no stereo match are not
//    searched again for detect_block_frames frames.
#include <cstdint>
#include <utility>
#include <vector>

#include "dataset/calibration.h"
#include "track/frame_context.h"
#include "track/tracker_config.h"

namespace lmsckf::track {

/// Copies the calibration and the config; keeps no per-frame state between frames (the FrameContext carries it).
class BirthPhase {
 public:
  BirthPhase(const StereoCalibration& calibration, const TrackerConfig& config);

  /// Ends tracks of ctx.tracks over the age limit or the grid budget
  /// (stats.expired_age, pruned_grid).
  void prune(FrameContext& ctx) const;
  /// Appends new candidates (id 0, age 1) found in ctx.image0 (reads
  /// noise_var0, noise_sigma0, frame_index; stats.detected, rejected_noisy_new).
  void detect(FrameContext& ctx);
  /// Gives the candidates left in ctx.tracks (id 0, after the stereo phase) their
  /// birth alignment template (when birth_align).
  void alignTemplates(FrameContext& ctx) const;
  /// Remembers ctx.unmatched_new as blocked spots (when detect_block_frames > 0).
  void block(const FrameContext& ctx);
  /// Forgets the blocked spots.
  void reset() { blocked_.clear(); }
  /// The FAST threshold for a cam0 noise sigma (grey levels):
  /// fast_threshold, or the noise-relative one when fast_noise_factor > 0.
  int fastThreshold(double noise_sigma0) const;
  /// The per-cell retry threshold (TrackerConfig::fast_retry_noise_factor); 0 = no retry. After fastThreshold.
  int retryThreshold(double noise_sigma0) const;

 private:
  CameraModel model0_;
  TrackerConfig config_;
  TrackerConfig detect_config_;  ///< config_ with this frame's FAST threshold
  /// Spots of recent candidates without a stereo match, with the frame index.
  std::vector<std::pair<cv::Point2f, uint64_t>> blocked_;
};

}  // namespace lmsckf::track

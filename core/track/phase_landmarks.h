#pragma once
// Phase 4 of StereoTracker::track(): the landmark check (landmark_check.h) on
// the tracks that left the stereo phase: a track inconsistent with its
// landmark in cam0 ends; an inconsistent cam1 observation is dropped and the
// track's next stereo match is seeded from the landmark's depth.
#include <vector>

#include "dataset/calibration.h"
#include "track/frame_context.h"
#include "track/landmark_check.h"
#include "track/tracker_config.h"

namespace lmsckf::track {

/// Owns the LandmarkCheck (landmarks persist across frames); copies the calibration and the config.
class LandmarkPhase {
 public:
  /// config.landmark_check holds the gates (its `enabled` is the caller's business).
  LandmarkPhase(const StereoCalibration& calibration, const TrackerConfig& config);

  /// Checks ctx.tracks (ids assigned); reads ctx.prior; updates
  /// stats.stereo_matched and the landmark_* counts.
  void run(FrameContext& ctx);
  /// Forgets every landmark.
  void reset() { check_.reset(); }

 private:
  static LandmarkCheckOptions options(const LandmarkCheckConfig& config);

  LandmarkCheck check_;
  std::vector<LandmarkObservation> obs_;  ///< scratch
};

}  // namespace lmsckf::track

#pragma once
// Divergence detection: covariance (finite, positive diagonal, bounded
// sigmas), state (finite, velocity bound) and innovation (a run of frames in
// which most features fail the chi2 gate) checks.
#include <string>

#include "msckf/msckf_config.h"
#include "msckf/state.h"
#include "msckf/window.h"

namespace lmsckf::msckf {

/// Divergence detector of the filter after each frame (thresholds from MsckfConfig, copied).
class HealthMonitor {
 public:
  explicit HealthMonitor(const MsckfConfig& config) : config_(config) {}

  /// Checks the state after a frame's updates. Returns "" when healthy,
  /// otherwise the reason of the divergence.
  std::string check(const FilterState& x, const UpdateStats& frame_stats);
  void reset() { bad_nis_frames_ = 0; }
  int badNisFrames() const { return bad_nis_frames_; }

 private:
  MsckfConfig config_;
  int bad_nis_frames_ = 0;
};

}  // namespace lmsckf::msckf

#pragma once
// The corrector's rest phases on top of the one stillness detector (common/stillness.h): a window counts as at rest
// when the detector says still (little scatter, gravity direction unchanged between the window's halves: robust to
// rotor vibration, which is zero-mean) and - within one rest phase - the gravity direction did not drift from its
// direction when the phase began (a slow steady rotation passes the window tests; its tilt keeps growing against
// that anchor). After such a drift no rest is reported until clear motion has been seen.
#include <Eigen/Core>

#include "bias/gyro_bias_config.h"
#include "common/stillness.h"

namespace lmsckf::bias {

/// Rest-phase state of the corrector (copies its config). Not thread-safe; one call of update() per sample.
class RestDetector {
 public:
  explicit RestDetector(const GyroBiasConfig& cfg) : cfg_(cfg) {}

  /// One sample: `candidate` = the caller's verdict on the window (the detector's `still` and the rate agreeing
  /// with the bias). Returns whether the sample counts as at rest after the rest-phase anchor test.
  bool update(bool candidate, const StillnessReport& window);
  /// Forgets the rest phase (after an IMU gap).
  void reset() { in_rest_ = blocked_ = false; }

 private:
  GyroBiasConfig cfg_;
  bool in_rest_ = false;
  bool blocked_ = false;  ///< anchor violated: no rest until motion is seen
  Eigen::Vector3d anchor_acc_mps2_ = Eigen::Vector3d::Zero();
};

}  // namespace lmsckf::bias

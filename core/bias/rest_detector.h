#pragma once
// The corrector's zero-rate (at rest) detector on the MotionWindow's statistics: the platform is at rest when the
// gyro and the accelerometer scatter little across the window and the gravity direction did not move between the
// window's halves (robust to rotor vibration, which is zero-mean), and - within one rest phase - did not drift from
// its direction when the phase began (a slow steady rotation passes the window tests; its tilt keeps growing
// against that anchor). After such a drift no rest is reported until clear motion has been seen.
#include <Eigen/Core>

#include "bias/gyro_bias_config.h"
#include "bias/motion_window.h"

namespace lmsckf::bias {

class RestDetector {
 public:
  explicit RestDetector(const GyroBiasConfig& cfg) : cfg_(cfg) {}

  /// Window tests only (static_window_s full, per-axis gyro / accelerometer std below their maxima).
  bool windowStill(const MotionStats& st) const;
  /// One sample: `candidate` = the caller's verdict from the window tests (windowStill, tilt change, the rate
  /// agreeing with the bias). Returns whether the sample counts as at rest after the rest-phase anchor test.
  bool update(bool candidate, const MotionStats& st);
  /// Forgets the rest phase (after an IMU gap).
  void reset() { in_rest_ = blocked_ = false; }

 private:
  GyroBiasConfig cfg_;
  bool in_rest_ = false;
  bool blocked_ = false;  ///< anchor violated: no rest until motion is seen
  Eigen::Vector3d anchor_acc_mps2_ = Eigen::Vector3d::Zero();
};

}  // namespace lmsckf::bias

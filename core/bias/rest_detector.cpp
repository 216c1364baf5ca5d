#include "bias/rest_detector.h"

#include <cmath>

namespace lmsckf::bias {

bool RestDetector::windowStill(const MotionStats& st) const {
  return st.full && (st.gyro_std_radps.array() < cfg_.static_gyro_std_max_radps).all() &&
         (st.acc_std_mps2.array() < cfg_.static_acc_std_max_mps2).all();
}

bool RestDetector::update(bool candidate, const MotionStats& st) {
  if (blocked_) {
    // Re-arm only on clear motion (the window tests flicker near their limits).
    if (!windowStill(st) || st.tilt_change_rad >= 2.0 * cfg_.static_tilt_change_max_rad) blocked_ = false;
    return false;
  }
  if (!candidate) {
    in_rest_ = false;
    return false;
  }
  if (!in_rest_) {
    in_rest_ = true;
    anchor_acc_mps2_ = st.acc_mean_mps2;
    return true;
  }
  const double drift =
      std::atan2(anchor_acc_mps2_.cross(st.acc_mean_mps2).norm(), anchor_acc_mps2_.dot(st.acc_mean_mps2));
  if (drift >= cfg_.static_tilt_change_max_rad) {
    in_rest_ = false;
    blocked_ = true;
    return false;
  }
  return true;
}

}  // namespace lmsckf::bias

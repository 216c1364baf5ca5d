#include "bias/rest_detector.h"

#include <Eigen/Geometry>
#include <cmath>

namespace lmsckf::bias {

bool RestDetector::update(bool candidate, const StillnessReport& st) {
  const StillnessConfig& sc = cfg_.stillness;
  if (blocked_) {
    // Re-arm only on clear motion (the window tests flicker near their limits).
    const bool scatter = (sc.max_gyro_std_radps > 0 && st.gyro_std_radps > sc.max_gyro_std_radps) ||
                         (sc.max_acc_std_mps2 > 0 && st.acc_std_mps2 > sc.max_acc_std_mps2);
    if (!st.enough_data || scatter || st.tilt_change_rad >= 2.0 * sc.max_tilt_change_rad) blocked_ = false;
    return false;
  }
  if (!candidate) {
    in_rest_ = false;
    return false;
  }
  if (!in_rest_) {
    in_rest_ = true;
    anchor_acc_mps2_ = st.mean_acc_mps2;
    return true;
  }
  const double drift =
      std::atan2(anchor_acc_mps2_.cross(st.mean_acc_mps2).norm(), anchor_acc_mps2_.dot(st.mean_acc_mps2));
  if (sc.max_tilt_change_rad > 0 && drift >= sc.max_tilt_change_rad) {
    in_rest_ = false;
    blocked_ = true;
    return false;
  }
  return true;
}

}  // namespace lmsckf::bias

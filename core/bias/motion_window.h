#pragma once
// Sliding-window statistics of the IMU stream that drive the gravity gate and
// the static (zero-rate) detector. Recomputed from the stored samples on each
// push (windows are ~100 samples): no running sums that drift.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>

#include "common/imu_buffer.h"
#include "common/types.h"

namespace lmsckf::bias {

struct MotionStats {
  bool full = false;  ///< the static window holds N samples
  Eigen::Vector3d gyro_mean_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_std_radps = Eigen::Vector3d::Zero();  ///< per axis, static window
  Eigen::Vector3d acc_std_mps2 = Eigen::Vector3d::Zero();    ///< per axis, static window
  Eigen::Vector3d acc_mean_mps2 = Eigen::Vector3d::Zero();   ///< static window
  double tilt_change_rad = 0.0;                              ///< angle between mean acc of the window's two halves
  Eigen::Vector3d acc_lp_mps2 = Eigen::Vector3d::Zero();     ///< short moving average
  Eigen::Vector3d gyro_lp_radps = Eigen::Vector3d::Zero();   ///< short moving average
  double jerk_lp_mps3 = 0.0;                                 ///< |acc_lp(now) - acc_lp(lowpass window ago)| / that time
};

class MotionWindow {
 public:
  /// `static_n` samples for the detector, `lowpass_n` for the gate signals.
  MotionWindow(std::size_t static_n, std::size_t lowpass_n, double nominal_dt_s);
  /// Adds a sample (newer than the last one: the corrector validates order) and recomputes the statistics.
  void push(const ImuSample& s);
  void clear() { samples_.clear(); }
  std::size_t staticSize() const { return static_n_; }
  const MotionStats& stats() const { return stats_; }

 private:
  std::size_t static_n_, lowpass_n_;
  double nominal_dt_s_;
  ImuBuffer samples_;  ///< the last max(static_n, 2 lowpass_n) samples
  MotionStats stats_;
};

}  // namespace lmsckf::bias

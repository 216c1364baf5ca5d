#pragma once
// The corrector's sliding window of IMU samples: the short moving averages that
// drive the gravity gate, and the samples the rest detector judges
// (common/stillness.h). Recomputed from the stored samples on each push
// (windows are ~100 samples): no running sums that drift.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>

#include "common/imu_buffer.h"
#include "common/types.h"

namespace lmsckf::bias {

/// The gravity gate's signals.
struct MotionStats {
  Eigen::Vector3d acc_lp_mps2 = Eigen::Vector3d::Zero();    ///< short moving average
  Eigen::Vector3d gyro_lp_radps = Eigen::Vector3d::Zero();  ///< short moving average
  double jerk_lp_mps3 = 0.0;                                ///< |acc_lp(now) - acc_lp(lowpass window ago)| / that time
};

/// The last samples of the stream (a copy; capacity fixed at construction) and the gate signals on them.
/// Not thread-safe; samples must come in time order (the corrector validates them).
class MotionWindow {
 public:
  /// Keeps at least `rest_n` samples for the rest detector; `lowpass_n` for the gate signals.
  MotionWindow(std::size_t rest_n, std::size_t lowpass_n, double nominal_dt_s);
  /// Adds a sample (newer than the last one: the corrector validates order) and recomputes the statistics.
  void push(const ImuSample& s);
  void clear() { samples_.clear(); }
  const MotionStats& stats() const { return stats_; }
  /// The stored samples (the last max(rest_n + 1, 2 lowpass_n)).
  const ImuBuffer& samples() const { return samples_; }

 private:
  std::size_t lowpass_n_;
  double nominal_dt_s_;
  ImuBuffer samples_;  ///< the last max(rest_n + 1, 2 lowpass_n) samples
  MotionStats stats_;
};

}  // namespace lmsckf::bias

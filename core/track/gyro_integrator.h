#pragma once
// Integrates the (bias-compensated) gyro between two frame stamps into the
// inter-frame rotation R_I0_I1 (orientation of the IMU at t1 in the IMU frame
// at t0), the rotation prior of the tracker.
#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "common/imu_buffer.h"
#include "common/types.h"

namespace lmsckf::track {

/// Owns a bounded copy of the recent gyro samples (at most `capacity`); integrate() fails across a hole longer
/// than max_gap_s (s). Not thread-safe; samples in time order.
class GyroIntegrator {
 public:
  GyroIntegrator(int capacity, double max_gap_s);

  /// Buffers one sample. Non-increasing stamps are dropped (counted in
  /// droppedSamples()); non-finite readings throw InputError("imu", ...).
  void add(const ImuSample& sample);
  /// Subtracted from every gyro reading at integration time (rad/s, IMU frame).
  void setBias(const Eigen::Vector3d& bias_radps) { bias_radps_ = bias_radps; }
  const Eigen::Vector3d& bias() const { return bias_radps_; }

  /// R_I0_I1 from dR/dt = R [w - b]x, with w linearly interpolated between
  /// samples and evaluated at each sub-interval's midpoint. nullopt when the
  /// samples do not cover [t0, t1] without a hole longer than max_gap_s (an
  /// IMU gap) or when t1 < t0.
  std::optional<Eigen::Matrix3d> integrate(int64_t t0_ns, int64_t t1_ns) const;

  /// Forgets samples older than t_ns (keeps the one just before it).
  void discardBefore(int64_t t_ns);

  size_t size() const { return samples_.size(); }
  uint64_t droppedSamples() const { return samples_.droppedSamples(); }

 private:
  Eigen::Vector3d rateAt(size_t i_before, int64_t t_ns) const;

  ImuBuffer samples_;  ///< the core's one IMU buffer (ordering, capacity, dropped count)
  int64_t max_gap_ns_;
  Eigen::Vector3d bias_radps_ = Eigen::Vector3d::Zero();
};

}  // namespace lmsckf::track

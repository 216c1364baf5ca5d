#pragma once
// The one IMU sample buffer of the core: a time-ordered window of ImuSample with strictly increasing stamps,
// bounded by a capacity (count) and/or trimmed by time by its owner. Used by the MSCKF (history for the still
// detector and restarts, samples pending propagation), the gyro-bias corrector's MotionWindow, and meant for the
// tracker's GyroIntegrator (add with a capacity, discardBefore, upperBound + indexing for integration).
// The buffer checks ordering only: each owner applies its own policy to non-finite readings before add().
#include <cstddef>
#include <cstdint>
#include <deque>

#include "common/types.h"

namespace lmsckf {

/// The measurement at time t on the straight line between samples a and b (a.t_ns <= t <= b.t_ns; b when
/// a and b share a stamp).
ImuSample interpolateImu(const ImuSample& a, const ImuSample& b, int64_t t_ns);

/// Owns its samples (copies); not thread-safe. Indices and iterators are invalidated by add() and the removals.
class ImuBuffer {
 public:
  using const_iterator = std::deque<ImuSample>::const_iterator;

  /// capacity: the oldest samples are dropped beyond this many; 0 = unbounded.
  explicit ImuBuffer(std::size_t capacity = 0) : capacity_(capacity) {}

  /// Appends s when it is newer than the last sample; otherwise drops it (counted in droppedSamples()).
  /// Returns whether it was added.
  bool add(const ImuSample& s);

  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  /// Oldest first; i < size() (front(), back(): not empty) is the caller's precondition.
  const ImuSample& operator[](std::size_t i) const { return samples_[i]; }
  const ImuSample& front() const { return samples_.front(); }
  const ImuSample& back() const { return samples_.back(); }
  const_iterator begin() const { return samples_.begin(); }
  const_iterator end() const { return samples_.end(); }
  /// Index of the first sample with stamp > t_ns (size() when none).
  std::size_t upperBound(int64_t t_ns) const;

  /// The longest time between consecutive samples that bracket [t0_ns, t1_ns] (from the last sample at or before
  /// t0_ns to the first at or after t1_ns; the buffer's ends where there is none), ns; 0 when empty. A stalled
  /// driver shows as a spacing far above the sample period: sampleAt() would interpolate across it.
  int64_t longestSpacingNs(int64_t t0_ns, int64_t t1_ns) const;

  /// The measurement at t_ns: interpolated between its neighbours, held constant beyond the ends (stamp t_ns);
  /// a zero reading at t_ns when the buffer is empty.
  ImuSample sampleAt(int64_t t_ns) const;

  /// Removes every sample with stamp < t_ns.
  void dropBefore(int64_t t_ns);
  /// Removes samples older than t_ns but keeps the last one at or before it (the interpolation anchor).
  void discardBefore(int64_t t_ns);
  void popFront() { samples_.pop_front(); }  ///< precondition: not empty
  void clear() { samples_.clear(); }

  /// Samples add() rejected as not newer than the last one, since construction (clear() keeps the count).
  uint64_t droppedSamples() const { return dropped_; }

 private:
  std::deque<ImuSample> samples_;
  std::size_t capacity_;
  uint64_t dropped_ = 0;
};

}  // namespace lmsckf

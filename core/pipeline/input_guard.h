#pragma once
// The input policy of lmsckf_run and the DDS components, one decision for
// both: an input item that is bad - an undecodable image, an image of the
// wrong encoding, type or size, a non-finite IMU sample, an IMU sample whose
// stamp is not after the last accepted one (a duplicate included), a
// malformed row or message - is DROPPED, COUNTED by fault and LOGGED with
// its name (file:line, or topic and stamp), and processing goes on. In
// strict mode (`lmsckf_run --strict`) the first one stops the run instead:
// it is counted and logged, then thrown as StrictStop (an InputError).
//
// What makes an item bad is written once in common/input_check.h (the dataset
// readers and the DDS conversions throw the same errors); this class is the
// what-happens-then. Not thread-safe: the owner serializes access.
#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "common/error.h"
#include "common/types.h"

namespace lmsckf::pipeline {

/// What a strict InputGuard throws at the first bad input (same message).
class StrictStop : public InputError {
 public:
  explicit StrictStop(const InputError& e) : InputError(e) {}
};

/// Counts and logs dropped input items and tracks the last accepted IMU stamp; copies the log callback.
class InputGuard {
 public:
  /// Receives one line per dropped item: "<fault>: <source>: <what>".
  using Log = std::function<void(const std::string& line)>;

  /// `log` empty: nothing is logged (the counts still are).
  explicit InputGuard(bool strict = false, Log log = {});

  /// True when `sample` may be fed: finite, and stamped after the last
  /// accepted sample. Otherwise dropped (kNonFinite, kOutOfOrder) under
  /// `source` (e.g. "/imu0"; the stamp is appended). Every reject goes through reject(), so in strict mode a
  /// bad item throws StrictStop instead of returning false (here and in acceptStereo).
  bool acceptImu(const ImuSample& sample, const std::string& source);
  /// True when cam0 (and cam1, when present) are mono8 of `width` x `height`
  /// (`width` <= 0: any size); otherwise the frame is dropped (kWrongFormat).
  bool acceptStereo(const StereoImages& images, int width, int height, const std::string& source);
  /// An item that could not be read or converted (the error names it): counted
  /// under its fault and dropped; in strict mode thrown as StrictStop after counting.
  void reject(const InputError& error);

  bool strict() const { return strict_; }  ///< whether the first bad item throws StrictStop
  /// Items dropped so far, in all and by fault.
  uint64_t dropped() const { return total_; }
  uint64_t dropped(InputFault fault) const { return counts_[static_cast<size_t>(fault)]; }
  /// "none", or "3 (non_finite 1, out_of_order 1, undecodable 1)".
  std::string summary() const;
  /// Message of the first dropped item ("" if none).
  const std::string& first() const { return first_; }

  /// Number of InputFault values (size of the per-fault counts).
  static constexpr size_t kFaults = static_cast<size_t>(InputFault::kWrongFormat) + 1;

 private:
  bool strict_;
  Log log_;
  bool have_imu_ = false;
  int64_t last_imu_t_ns_ = 0;
  std::array<uint64_t, kFaults> counts_{};
  uint64_t total_ = 0;
  std::string first_;
};

}  // namespace lmsckf::pipeline

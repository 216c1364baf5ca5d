#pragma once
// lmsckf_replay --inject: faults put into the published streams on purpose, for
// the fault-injection suite (tests/faults, docs/reliability.md).
//
//   --inject ITEM[,ITEM...] [--seed N]      times T are seconds after the clip's first frame
//     drop-images=P       every image message dropped with probability P (seeded)
//     imu-gap=T:D         no IMU sample in [T, T+D)
//     imu-duplicate=T:N   the N IMU samples from T published twice each
//     imu-reorder=T:N     from T, N pairs of consecutive IMU samples published in swapped order
//     imu-nan=T           the first IMU sample at or after T gets a NaN gyro x
//     imu-inf=T           ... an infinite acceleration z
//     corrupt-image=T     the first cam0 image at or after T: data cut to half (length != step x height)
//     noise-image=T       ... its pixels replaced by uniform noise (a valid message with garbage content)
//     wrong-encoding=T    ... encoding "rgb8"
//     wrong-step=T        ... step = width - 1
//     burst=T:D:K         the stream in [T, T+D) published at K times the replay rate; after it the
//                         rate is the replay's again (no pause to fall back onto the old schedule);
//                         T counts from the start of the stream across --loop loops (the other
//                         faults' times are clip times: they recur in every loop)
// Items may repeat (two gaps). What was injected is counted per kind (counts()).
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "dds/messages.h"

namespace lmsckf::replay {

class FaultInjector {
 public:
  /// No faults.
  FaultInjector() = default;
  /// Parses the --inject list; throws InputError("--inject", ...) naming the bad item.
  FaultInjector(const std::string& spec, uint64_t seed);

  bool empty() const { return items_.empty(); }
  /// The clip's first frame stamp: the origin of every T.
  void setOrigin(int64_t first_frame_ns) { origin_ns_ = first_frame_ns; }

  /// Clip seconds by which bursts up to stamp `t_ns` moved the schedule ahead:
  /// the replay publishes t at (t - t0) / speed - burstAheadS(t) / speed.
  double burstAheadS(int64_t t_ns) const;

  /// The messages to publish for one IMU sample with clip stamp `t_ns` (original
  /// time base): none (a gap, or held back for a swap), one (maybe made
  /// non-finite), two (a duplicate, or a swapped pair).
  std::vector<sensor_msgs::msg::Imu> imu(const sensor_msgs::msg::Imu& msg, int64_t t_ns);
  /// Whether to publish one image message of a frame with clip stamp `t_ns`
  /// (false: dropped); a cam0 image may be corrupted in place.
  bool image(sensor_msgs::msg::Image& msg, int64_t t_ns, bool cam0);

  /// Injected faults so far by kind (dropped_images, imu_gap_samples,
  /// imu_duplicates, imu_swaps, imu_nan, imu_inf, corrupt_image, ...).
  const std::map<std::string, uint64_t>& counts() const { return counts_; }
  /// "kind n, kind n" ("" when nothing was injected).
  std::string summary() const;

 private:
  struct Item {
    std::string kind;
    double t_s = 0.0, d_s = 0.0, k = 0.0;
    int n = 0;
    bool done = false;
  };
  double rel(int64_t t_ns) const;

  std::vector<Item> items_;
  std::mt19937_64 rng_;
  int64_t origin_ns_ = 0;
  std::optional<sensor_msgs::msg::Imu> held_;  ///< first sample of a swapped pair
  std::map<std::string, uint64_t> counts_;
};

}  // namespace lmsckf::replay

#pragma once
// Puts IMU samples, gyro-bias estimates and frames that arrive on separate
// streams (DDS topics, so in any relative order) back into the timestamp order
// in which lmsckf_run (Pipeline) feeds the cores:
//   every IMU sample with t <= t_frame, then the frame (with the latest bias
//   estimate stamped <= t_frame), then later IMU samples.
// A frame is released once an IMU sample stamped at or after it has arrived
// (so all samples up to it are known: IMU is one ordered stream, and nothing
// newer than the frame is fed before it, so waiting for the next sample would
// add up to one IMU period, 5 ms at 200 Hz, of latency for nothing; EuRoC and
// lmsckf_synth stamp every camera frame with an IMU stamp, so the sample at
// the frame's stamp releases it) and, when a bias corrector runs, once its
// estimate for the last such sample has arrived; or, after `max_wait`,
// regardless (end of stream, a dead producer). In lossless replay the replay
// publishes one IMU sample past each frame before waiting, so the release
// never depends on the timeout and the result equals the offline pipeline's.
// lmsckf_run's events come in this order already: it passes them through the
// same queue (pipeline/ordered_run.h) so both sides apply one rule.
// Not thread-safe: the owner serializes access (components/dds/wait_for_event.h).
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "common/gyro_bias_estimate.h"
#include "common/types.h"

namespace lmsckf::pipeline {

/// `Frame` is the payload of a frame event (moved in and out; must be default-constructible). Owns copies of
/// everything pushed until pop() hands it out.
template <typename Frame>
class OrderedInputs {
 public:
  using Clock = std::chrono::steady_clock;
  /// Release rules and buffer bounds.
  struct Options {
    /// Hold a frame until the bias estimate for the last IMU sample before it has arrived (a corrector runs).
    bool wait_for_bias = false;
    /// The earlier rule: hold a frame until a sample *after* its stamp has
    /// arrived (same order, up to one IMU period later; kept for latency
    /// comparisons: components' --wait-next-imu).
    bool wait_for_next_imu = false;
    std::chrono::milliseconds max_wait{200};
    size_t max_frames = 8;  ///< older frames are dropped beyond this
    size_t max_imu = 2000;  ///< 10 s at 200 Hz; beyond, IMU is released without frames
  };
  /// One released item: an IMU sample or a frame.
  struct Event {
    enum class Kind { kImu, kFrame } kind = Kind::kImu;
    ImuSample imu;                         ///< kImu only
    int64_t t_ns = 0;                      ///< stamp of the sample or frame, ns
    Frame frame{};                         ///< kFrame only
    std::optional<GyroBiasEstimate> bias;  ///< for frames: latest estimate stamped <= t_ns
    bool forced = false;                   ///< released by the timeout
  };

  explicit OrderedInputs(Options options) : options_(options) {}

  /// Returns false (and counts a drop) for a sample not after the last one.
  bool pushImu(const ImuSample& s) {
    if (have_imu_ && s.t_ns <= last_imu_t_ns_) {
      ++drops_;
      return false;
    }
    have_imu_ = true;
    last_imu_t_ns_ = s.t_ns;
    imu_.push_back(s);
    return true;
  }
  /// Queues a bias estimate; one not newer than the last queued is ignored (not counted).
  void pushBias(const GyroBiasEstimate& b) {
    if (!bias_.empty() && b.t_ns <= bias_.back().t_ns) return;
    bias_.push_back(b);
  }
  /// Returns false (and counts a drop) for a frame not after the last one queued or released. Beyond
  /// max_frames waiting, the oldest is dropped (counted).
  bool pushFrame(int64_t t_ns, Frame f) {
    if ((!frames_.empty() && t_ns <= frames_.back().t_ns) || (have_frame_ && t_ns <= last_frame_out_t_ns_)) {
      ++drops_;
      ++frame_drops_;
      return false;
    }
    frames_.push_back(Pending{t_ns, std::move(f), Clock::now()});
    while (frames_.size() > options_.max_frames) {
      frames_.pop_front();
      ++drops_;
      ++frame_drops_;
    }
    return true;
  }

  /// No more input will come (end of a recorded sequence): from now on pop()
  /// releases every waiting frame (forced when it was not ready) and all IMU.
  void endOfStream() { end_of_stream_ = true; }

  /// Next event in pipeline order into `out`, if one is ready at `now`; false otherwise (`out` untouched).
  bool pop(Event& out, Clock::time_point now = Clock::now()) {
    if (!frames_.empty()) {
      const Pending& f = frames_.front();
      if (!imu_.empty() && imu_.front().t_ns <= f.t_ns) return popImu(out);
      const bool forced = end_of_stream_ || now - f.arrived >= options_.max_wait;
      if (!forced && !frameReady(f.t_ns)) return false;
      out.kind = Event::Kind::kFrame;
      out.t_ns = f.t_ns;
      out.frame = std::move(frames_.front().frame);
      out.forced = forced && !frameReady(f.t_ns);
      out.bias = biasAt(f.t_ns);
      have_frame_ = true;
      last_frame_out_t_ns_ = f.t_ns;
      frames_.pop_front();
      return true;
    }
    // No frame waiting: IMU is held (a frame older than it may still be in
    // flight on its own topic) unless the buffer overflows.
    if (end_of_stream_ ? !imu_.empty() : imu_.size() > options_.max_imu) return popImu(out);
    return false;
  }
  /// When the oldest waiting frame will be forced out (for timed waits).
  std::optional<Clock::time_point> deadline() const {
    if (frames_.empty()) return std::nullopt;
    return frames_.front().arrived + options_.max_wait;
  }
  /// IMU samples and frames dropped (out of order, or frames beyond max_frames).
  uint64_t drops() const { return drops_; }
  /// The frames among drops(): every frame pushed is dropped, pending or popped once.
  uint64_t frameDrops() const { return frame_drops_; }
  size_t pendingFrames() const { return frames_.size(); }
  size_t pendingImu() const { return imu_.size(); }

 private:
  struct Pending {
    int64_t t_ns;
    Frame frame;
    Clock::time_point arrived;
  };
  bool popImu(Event& out) {
    out.kind = Event::Kind::kImu;
    out.imu = imu_.front();
    out.t_ns = out.imu.t_ns;
    out.bias.reset();
    out.forced = false;
    last_fed_imu_t_ns_ = out.imu.t_ns;
    have_fed_imu_ = true;
    imu_.pop_front();
    return true;
  }
  bool frameReady(int64_t t_ns) const {
    // Every IMU sample <= t_ns that has arrived has been popped (checked by
    // the caller); one at or after the frame's stamp proves none is missing.
    if (!have_imu_ || last_imu_t_ns_ < t_ns) return false;
    if (options_.wait_for_next_imu && last_imu_t_ns_ == t_ns) return false;
    if (!options_.wait_for_bias) return true;
    if (!have_fed_imu_) return true;  // no IMU before the frame: nothing to wait for
    return !bias_.empty() && bias_.back().t_ns >= last_fed_imu_t_ns_;
  }
  std::optional<GyroBiasEstimate> biasAt(int64_t t_ns) {
    std::optional<GyroBiasEstimate> best;
    while (!bias_.empty() && bias_.front().t_ns <= t_ns) {
      best = bias_.front();
      bias_.pop_front();
    }
    if (best) {
      bias_.push_front(*best);  // still the latest <= later frames until a newer one
      last_bias_ = best;
    }
    return best ? best : last_bias_;
  }

  Options options_;
  std::deque<ImuSample> imu_;
  std::deque<GyroBiasEstimate> bias_;
  std::deque<Pending> frames_;
  std::optional<GyroBiasEstimate> last_bias_;
  bool have_imu_ = false, have_frame_ = false, have_fed_imu_ = false, end_of_stream_ = false;
  int64_t last_imu_t_ns_ = 0, last_frame_out_t_ns_ = 0, last_fed_imu_t_ns_ = 0;
  uint64_t drops_ = 0;
  uint64_t frame_drops_ = 0;
};

}  // namespace lmsckf::pipeline

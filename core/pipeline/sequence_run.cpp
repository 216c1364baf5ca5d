#include "pipeline/sequence_run.h"

#include <exception>
#include <utility>

#include "common/error.h"
#include "pipeline/ordered_inputs.h"

namespace lmsckf::pipeline {

namespace {

using Inputs = OrderedInputs<StereoImages>;

class Runner {
 public:
  Runner(SequencePlayer& player, Pipeline& pipe, const SequenceRunOptions& options)
      : player_(player),
        pipe_(pipe),
        options_(options),
        guard_(options.strict, options.log),
        inputs_(Inputs::Options{}) {}

  SequenceRunResult run() {
    try {
      play();
    } catch (const StrictStop& e) {
      r_.end = SequenceRunResult::End::kBadInput;
      r_.message = e.what();
      try {
        drain(true);  // everything before the bad input was good: finish it
      } catch (const std::exception& e2) {
        fail(e2);
      }
    } catch (const std::exception& e) {
      fail(e);
    }
    r_.dropped = guard_.dropped();
    r_.dropped_summary = guard_.summary();
    r_.order_drops = inputs_.drops();
    return std::move(r_);
  }

 private:
  void fail(const std::exception& e) {
    r_.end = SequenceRunResult::End::kError;
    r_.message = e.what();
  }

  void play() {
    SequencePlayer::Event ev;
    for (;;) {
      if (options_.stop_requested && options_.stop_requested()) {
        r_.end = SequenceRunResult::End::kInterrupted;
        return;
      }
      const double c0 = threadCpuMs(), w0 = wallMs();
      bool have = false;
      try {
        have = player_.next(ev);
      } catch (const InputError& e) {
        // The player has moved past the bad row or frame (SequencePlayer::next).
        if (e.fault() == InputFault::kUnspecified) throw;
        guard_.reject(e);
        continue;
      }
      if (!have) break;
      if (ev.kind == SequencePlayer::Event::Kind::kImu) {
        if (guard_.acceptImu(ev.imu, options_.imu_source)) inputs_.pushImu(ev.imu);
        drain(false);
        continue;
      }
      const double decode_cpu = threadCpuMs() - c0, decode_wall = wallMs() - w0;
      if (!guard_.acceptStereo(ev.stereo, options_.width, options_.height, "frame")) continue;
      // The lossless replay publishes a frame only once the previous one was
      // processed (released by its IMU sample or, in a gap, by the timeout):
      // one frame in the queue at a time.
      drain(true);
      const int64_t t = ev.stereo.t_ns;
      if (inputs_.pushFrame(t, std::move(ev.stereo))) decode_ = {decode_cpu, decode_wall};
      drain(false);
    }
    inputs_.endOfStream();
    drain(true);
  }

  /// Feeds every released event; `force` releases a waiting frame too.
  void drain(bool force) {
    Inputs::Event e;
    const Inputs::Clock::time_point now = force ? Inputs::Clock::time_point::max() : Inputs::Clock::time_point{};
    while (inputs_.pop(e, now)) {
      if (e.kind == Inputs::Event::Kind::kImu) {
        pipe_.addImu(e.imu);
      } else {
        frame(e);
      }
    }
  }

  void frame(Inputs::Event& e) {
    const FrameResult fr = pipe_.addStereo(e.frame);
    if (r_.frames == 0) r_.first_frame_ns = e.t_ns;
    r_.last_frame_ns = e.t_ns;
    ++r_.frames;
    // At most one frame waits in the queue (play()): this is the last one pushed.
    r_.decode_cpu_ms.push_back(decode_.first);
    r_.decode_wall_ms.push_back(decode_.second);
    r_.enhanced_frames += fr.enhanced ? 1 : 0;
    if (fr.odometry) {
      ++r_.frames_with_pose;
      if (r_.first_pose_ns < 0) r_.first_pose_ns = fr.t_ns;
      GroundTruthSample s;
      s.t_ns = fr.odometry->t_ns;
      s.p_W_B = fr.odometry->p_W_B;
      s.q_W_B_hamilton = fr.odometry->q_W_B_hamilton;
      if (s.p_W_B.allFinite() && s.q_W_B_hamilton.coeffs().allFinite()) r_.trajectory.push_back(s);
    }
    if (options_.on_frame) options_.on_frame(fr);
  }

  SequencePlayer& player_;
  Pipeline& pipe_;
  const SequenceRunOptions& options_;
  InputGuard guard_;
  Inputs inputs_;
  std::pair<double, double> decode_{0.0, 0.0};  ///< CPU, wall ms of the frame in the queue
  SequenceRunResult r_;
};

}  // namespace

SequenceRunResult runSequence(SequencePlayer& player, Pipeline& pipe, const SequenceRunOptions& options) {
  return Runner(player, pipe, options).run();
}

const char* toString(SequenceRunResult::End end) {
  switch (end) {
    case SequenceRunResult::End::kComplete:
      return "complete";
    case SequenceRunResult::End::kBadInput:
      return "stopped at bad input";
    case SequenceRunResult::End::kInterrupted:
      return "interrupted";
    case SequenceRunResult::End::kError:
      return "error";
  }
  return "?";
}

}  // namespace lmsckf::pipeline

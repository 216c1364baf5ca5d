#pragma once
// lmsckf_run's engine: one pass of a recorded sequence through the Pipeline,
// in the order the DDS graph's lossless replay gives the components (the same
// OrderedInputs queue) and under the same input policy (InputGuard). The run
// ends when the sequence ends, when a bad input stops it (strict mode), when
// `stop_requested` says so (a signal) or when a stage throws; in every case
// the result holds everything computed until then, for the caller to write.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dataset/ground_truth.h"
#include "dataset/sequence_source.h"
#include "pipeline/input_guard.h"
#include "pipeline/pipeline.h"

namespace lmsckf::pipeline {

/// How runSequence treats bad input and whom it tells; the callbacks run on the calling thread.
struct SequenceRunOptions {
  /// Stop at the first bad input instead of dropping it (`--strict`).
  bool strict = false;
  /// One line per dropped input (InputGuard::Log); empty: not logged.
  InputGuard::Log log;
  /// Polled before every event; true ends the run (SIGINT/SIGTERM).
  std::function<bool()> stop_requested;
  /// Called after every processed frame.
  std::function<void(const FrameResult&)> on_frame;
  /// Name of the IMU stream in messages (the CSV file: its rows are named by line).
  std::string imu_source = "imu0";
  /// Expected image size (the calibration's); <= 0: any.
  int width = 0, height = 0;
};

/// Everything a run computed, however it ended.
struct SequenceRunResult {
  enum class End {
    kComplete,     ///< the sequence was played to its end
    kBadInput,     ///< strict mode: stopped at the first bad input (`message`)
    kInterrupted,  ///< stop_requested
    kError,        ///< a stage or the reader threw (`message`)
  };
  End end = End::kComplete;
  std::string message;  ///< why it ended, for kBadInput and kError; else empty
  /// Finite poses of the body in the world, camera rate.
  std::vector<GroundTruthSample> trajectory;
  /// Per processed frame: decoding cost of its images [ms] (reading, not the pipeline).
  std::vector<double> decode_cpu_ms, decode_wall_ms;
  size_t frames = 0, frames_with_pose = 0, enhanced_frames = 0;  ///< processed frames, of which with a pose / enhanced
  int64_t first_frame_ns = 0, last_frame_ns = 0;                 ///< stamps of the first and last processed frame
  int64_t first_pose_ns = -1;                                    ///< -1: no pose
  /// Dropped inputs: InputGuard::summary(), and the total.
  std::string dropped_summary = "none";
  uint64_t dropped = 0;
  /// Frames the ordering queue dropped (stamp not after the previous frame).
  uint64_t order_drops = 0;
};

/// Plays `player` through `pipe`. Never throws for what happens during the
/// run (see SequenceRunResult::End); the result is valid in every case.
SequenceRunResult runSequence(SequencePlayer& player, Pipeline& pipe, const SequenceRunOptions& options);

/// "complete", "stopped at bad input", "interrupted", "error".
const char* toString(SequenceRunResult::End end);

}  // namespace lmsckf::pipeline

#pragma once
// Per-frame cost of each pipeline stage. Work done between two stereo frames
// (IMU-rate calls) is charged to the next frame, so every stage has one value
// per stereo frame. Times are CPU time of the calling thread (immune to the
// other processes sharing the machine) and wall time.
#include <cstdint>
#include <string>
#include <vector>

namespace lmsckf::pipeline {

/// CPU time of the calling thread [ms] (CLOCK_THREAD_CPUTIME_ID).
double threadCpuMs();
/// Monotonic wall clock [ms].
double wallMs();

/// Per-frame statistics of one stage (ms); p99 is the nearest-rank percentile.
struct TimingSummary {
  std::string stage;
  size_t frames = 0;  ///< frames closed by endFrame()
  double cpu_mean_ms = 0.0, cpu_p99_ms = 0.0, cpu_max_ms = 0.0, cpu_total_ms = 0.0;
  double wall_mean_ms = 0.0, wall_p99_ms = 0.0, wall_total_ms = 0.0;
};

/// Accumulates one stage's time per frame; not thread-safe (the Span must run on the thread that does the work).
class StageTimer {
 public:
  explicit StageTimer(std::string stage) : stage_(std::move(stage)) {}

  /// RAII span charged to the current frame.
  class Span {
   public:
    explicit Span(StageTimer& t) : t_(t), cpu0_(threadCpuMs()), wall0_(wallMs()) {}
    ~Span() {
      t_.cur_cpu_ms_ += threadCpuMs() - cpu0_;
      t_.cur_wall_ms_ += wallMs() - wall0_;
    }
    Span(const Span&) = delete;
    Span& operator=(const Span&) = delete;

   private:
    StageTimer& t_;
    double cpu0_, wall0_;
  };

  /// Closes the current frame's accumulation.
  void endFrame();
  TimingSummary summary() const;
  /// One value per closed frame, ms.
  const std::vector<double>& cpuPerFrameMs() const { return cpu_ms_; }
  const std::vector<double>& wallPerFrameMs() const { return wall_ms_; }
  const std::string& stage() const { return stage_; }

 private:
  std::string stage_;
  double cur_cpu_ms_ = 0.0, cur_wall_ms_ = 0.0;
  std::vector<double> cpu_ms_, wall_ms_;
};

/// Summary of per-frame values that are sums of several stages. p99 is the
/// nearest-rank percentile (common/statistics.h); an empty input gives zeros.
TimingSummary summarize(const std::string& stage, const std::vector<double>& cpu_ms,
                        const std::vector<double>& wall_ms);

}  // namespace lmsckf::pipeline

#include "pipeline/stage_timer.h"

#include <time.h>

#include <algorithm>
#include <numeric>

#include "common/statistics.h"

namespace lmsckf::pipeline {

namespace {
double clockMs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
}  // namespace

double threadCpuMs() {
  return clockMs(CLOCK_THREAD_CPUTIME_ID);
}
double wallMs() {
  return clockMs(CLOCK_MONOTONIC);
}

void StageTimer::endFrame() {
  cpu_ms_.push_back(cur_cpu_ms_);
  wall_ms_.push_back(cur_wall_ms_);
  cur_cpu_ms_ = 0.0;
  cur_wall_ms_ = 0.0;
}

TimingSummary summarize(const std::string& stage, const std::vector<double>& cpu_ms,
                        const std::vector<double>& wall_ms) {
  TimingSummary s;
  s.stage = stage;
  s.frames = cpu_ms.size();
  if (cpu_ms.empty()) return s;
  const double n = static_cast<double>(cpu_ms.size());
  s.cpu_total_ms = std::accumulate(cpu_ms.begin(), cpu_ms.end(), 0.0);
  s.cpu_mean_ms = s.cpu_total_ms / n;
  s.cpu_p99_ms = percentile(cpu_ms, 99.0).value_or(0.0);
  s.cpu_max_ms = *std::max_element(cpu_ms.begin(), cpu_ms.end());
  s.wall_total_ms = std::accumulate(wall_ms.begin(), wall_ms.end(), 0.0);
  s.wall_mean_ms = wall_ms.empty() ? 0.0 : s.wall_total_ms / static_cast<double>(wall_ms.size());
  s.wall_p99_ms = percentile(wall_ms, 99.0).value_or(0.0);
  return s;
}

TimingSummary StageTimer::summary() const {
  return summarize(stage_, cpu_ms_, wall_ms_);
}

}  // namespace lmsckf::pipeline

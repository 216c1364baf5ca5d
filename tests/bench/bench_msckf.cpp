// Backend time per stereo frame (propagation + augmentation + updates +
// pruning) on the simulated room with ~150 features and a 20-clone window.
// Per-frame times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that
// other processes on the shared machine do not inflate them; the benchmark's
// own "Time" column is wall time.
//   taskset -c 0 build/bin/bench_msckf --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <vector>

#include "dataset/calibration.h"
#include "msckf/estimator.h"
#include "msckf/sim.h"

namespace {

using lmsckf::msckf::Estimator;
using lmsckf::msckf::MsckfConfig;

double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

const lmsckf::msckf::test::Simulator& simulation() {
  static const lmsckf::msckf::test::Simulator sim = [] {
    lmsckf::msckf::test::SimConfig sc;
    sc.duration_s = 20.0;
    sc.still_s = 1.5;
    sc.max_features = 150;
    return lmsckf::msckf::test::Simulator(sc, lmsckf::eurocDefaultCalibration());
  }();
  return sim;
}

void runSequence(benchmark::State& state, const MsckfConfig& cfg) {
  const auto& sim = simulation();
  std::vector<double> ms;
  double features = 0.0;
  for (auto _ : state) {
    Estimator est(lmsckf::eurocDefaultCalibration(), cfg);
    ms.clear();
    size_t k = 0;
    for (const auto& fr : sim.frames) {
      while (k < sim.imu.size() && sim.imu[k].t_ns <= fr.t_ns) est.addImu(sim.imu[k++]);
      const double t0 = cpuMs();
      const auto odo = est.addFeatures(fr);
      const double dt = cpuMs() - t0;
      if (odo) ms.push_back(dt);
      benchmark::DoNotOptimize(odo);
      features += static_cast<double>(fr.features.size());
    }
  }
  std::sort(ms.begin(), ms.end());
  double sum = 0.0;
  for (const double v : ms) sum += v;
  state.counters["frame_mean_ms"] = ms.empty() ? 0.0 : sum / static_cast<double>(ms.size());
  state.counters["frame_p99_ms"] = ms.empty() ? 0.0 : ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  state.counters["frame_max_ms"] = ms.empty() ? 0.0 : ms.back();
  state.counters["features_per_frame"] =
      features / static_cast<double>(sim.frames.size()) / static_cast<double>(state.iterations());
}

void BM_MsckfFrame(benchmark::State& state) {
  runSequence(state, MsckfConfig());
}
BENCHMARK(BM_MsckfFrame)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_MsckfFrameNoOc(benchmark::State& state) {
  MsckfConfig cfg;
  cfg.observability_constraint = false;
  runSequence(state, cfg);
}
BENCHMARK(BM_MsckfFrameNoOc)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();

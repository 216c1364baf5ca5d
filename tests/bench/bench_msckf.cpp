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

#include "common/statistics.h"
#include "dataset/calibration.h"
#include "msckf/estimator.h"
#include "msckf/sim.h"
#include "msckf/update.h"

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
  state.counters["frame_p99_ms"] = lmsckf::percentile(ms, 99.0).value_or(0.0);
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

void BM_MsckfFrameTimeOffset(benchmark::State& state) {
  MsckfConfig cfg;
  cfg.time_offset.enabled = true;
  runSequence(state, cfg);
}
BENCHMARK(BM_MsckfFrameTimeOffset)->Unit(benchmark::kMillisecond)->Iterations(1);

// Chi-squared gating of the tracks that end in one frame: 30 features, each
// seen in stereo in all 20 clones of the window (the costly case at p99).
// Dense: H P_kk H^T per feature; cached: one Cholesky factor of P_kk shared.
struct GateProblem {
  lmsckf::msckf::FilterState x;
  std::vector<lmsckf::msckf::FeatureJacobian> features;
};

const GateProblem& gateProblem() {
  static const GateProblem g = [] {
    using namespace lmsckf::msckf;
    GateProblem p;
    const int clones = 20;
    for (int k = 0; k < clones; ++k) {
      CamState c;
      c.t_ns = k;
      c.p_G_C0 = Eigen::Vector3d(0.05 * k, 0.01 * k, 0.0);
      c.p_G_C0_null = c.p_G_C0;
      p.x.clones.emplace(k, c);
    }
    const int n = p.x.dim();
    const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n) * 1e-3;
    p.x.P = A * A.transpose() + Eigen::MatrixXd::Identity(n, n) * 1e-6;
    Eigen::Isometry3d T_C1_C0 = Eigen::Isometry3d::Identity();
    T_C1_C0.translation() = Eigen::Vector3d(-0.11, 0.0, 0.0);
    std::vector<int64_t> ids;
    for (int k = 0; k < clones; ++k) ids.push_back(k);
    for (int i = 0; i < 30; ++i) {
      Feature f;
      f.p_G = Eigen::Vector3d(0.3 * (i % 6) - 0.8, 0.2 * (i / 6) - 0.5, 4.0 + 0.1 * i);
      for (const auto& [t, c] : p.x.clones) {
        const Eigen::Vector3d p0 = c.R_C0_G() * (f.p_G - c.p_G_C0), p1 = T_C1_C0 * p0;
        StereoObservation z;
        z.xy0 = p0.head<2>() / p0.z() + Eigen::Vector2d(1e-3, -1e-3);
        z.has_cam1 = true;
        z.xy1 = p1.head<2>() / p1.z();
        f.observations[t] = z;
      }
      FeatureJacobian fj;
      featureJacobian(f, p.x, ids, T_C1_C0, true, Eigen::Vector3d(0, 0, -9.81), fj);
      p.features.push_back(fj);
    }
    return p;
  }();
  return g;
}

void BM_GateDense(benchmark::State& state) {
  const GateProblem& g = gateProblem();
  for (auto _ : state)
    for (const auto& fj : g.features) benchmark::DoNotOptimize(lmsckf::msckf::mahalanobis(fj, g.x, 1e-5));
}
BENCHMARK(BM_GateDense)->Unit(benchmark::kMillisecond);

void BM_GateCached(benchmark::State& state) {
  const GateProblem& g = gateProblem();
  for (auto _ : state) {
    lmsckf::msckf::FeatureGate gate(g.x, 1e-5);
    for (const auto& fj : g.features) benchmark::DoNotOptimize(gate.mahalanobis(fj));
  }
}
BENCHMARK(BM_GateCached)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

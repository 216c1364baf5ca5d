// Synthetic generator cost: one stereo frame (render both cameras + sensor
// model) and building the world (spline fit, rays, scene). Run one core:
//   taskset -c 0 build/bin/bench_synth --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "synth/generator.h"

namespace {

lmsckf::synth::SynthConfig benchConfig() {
  lmsckf::synth::SynthConfig c;
  c.builtin = "figure8";
  c.duration_s = 4.0;
  c.difficulty = "difficult";
  return c;
}

void BM_SynthStereoFrame(benchmark::State& state) {
  const lmsckf::synth::SyntheticWorld world(benchConfig());
  size_t k = 0;
  for (auto _ : state) {
    lmsckf::StereoImages st = world.renderStereo(k);
    benchmark::DoNotOptimize(st.cam0.data);
    k = (k + 7) % world.frameStamps().size();
  }
}
BENCHMARK(BM_SynthStereoFrame)->Unit(benchmark::kMillisecond);

void BM_SynthWorldSetup(benchmark::State& state) {
  for (auto _ : state) {
    lmsckf::synth::SyntheticWorld world(benchConfig());
    benchmark::DoNotOptimize(world.radianceScale());
  }
}
BENCHMARK(BM_SynthWorldSetup)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

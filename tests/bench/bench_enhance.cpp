// Timing of the enhancement paths on real 752x480 EuRoC V1_01 stereo pairs
// (bundled excerpt), darkened as in docs/enhance.md. Run on one core:
//   taskset -c 1 build/bin/bench_enhance --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Compare every path with ClaheOnlyPair/OpenCvClahePair of the same run: the
// machine is shared, absolute times move with the load, ratios much less.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/test_paths.h"
#include "enhance/darkening.h"
#include "enhance/stereo_enhancer.h"

using namespace lmsckf;
using namespace lmsckf::enhance;

namespace {

cv::Mat loadFrame(int cam) {
  const std::filesystem::path dir = std::filesystem::path(test::testDataDir()) / "euroc_v101_excerpt" / "mav0" /
                                    ("cam" + std::to_string(cam)) / "data";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return cv::imread(files.at(0).string(), cv::IMREAD_GRAYSCALE);
}

cv::Mat darken(const cv::Mat& img, unsigned seed) {
  DarkeningModel m;
  m.gain = 0.15;
  m.read_sigma = 1.5;
  return darkenImage(img, m, seed);
}

// The issue-14 sensor: mean grey ~9, noise sigma ~2.5 (shot + read noise).
const StereoImages& noisyPair() {
  static const StereoImages p = [] {
    DarkeningModel m;
    m.gain = 0.065;
    m.read_sigma = 1.5;
    m.shot_dn = 0.5;
    StereoImages q;
    q.cam0 = darkenImage(loadFrame(0), m, 1);
    q.cam1 = darkenImage(loadFrame(1), m, 2);
    return q;
  }();
  return p;
}

const StereoImages& pair(bool dark) {
  static const StereoImages bright = [] {
    StereoImages p;
    p.cam0 = loadFrame(0);
    p.cam1 = loadFrame(1);
    return p;
  }();
  static const StereoImages dark_pair = [] {
    StereoImages p;
    p.cam0 = darken(bright.cam0, 1);
    p.cam1 = darken(bright.cam1, 2);
    return p;
  }();
  return dark ? dark_pair : bright;
}

void runOn(benchmark::State& state, Mode mode, const StereoImages& in, const char* what) {
  EnhanceConfig cfg;
  cfg.mode = mode;
  StereoEnhancer e(cfg);
  for (auto _ : state) {
    StereoImages out = e.process(in);
    benchmark::DoNotOptimize(out.cam0.data);
  }
  state.SetLabel(std::string(toString(e.lastStats().applied)) + ", " + what);
}

void runMode(benchmark::State& state, Mode mode, bool dark) {
  EnhanceConfig cfg;
  cfg.mode = mode;
  StereoEnhancer e(cfg);
  const StereoImages& in = pair(dark);
  for (auto _ : state) {
    StereoImages out = e.process(in);
    benchmark::DoNotOptimize(out.cam0.data);
  }
  state.SetLabel(std::string(toString(e.lastStats().applied)) + (dark ? ", dark pair" : ", bright pair"));
}

void ReferencePair(benchmark::State& s) {
  runMode(s, Mode::kReference, true);
}
void FastCombinedPair(benchmark::State& s) {
  runMode(s, Mode::kCombined, true);
}
void FastHomomorphicPair(benchmark::State& s) {
  runMode(s, Mode::kHomomorphic, true);
}
void ClaheOnlyPair(benchmark::State& s) {
  runMode(s, Mode::kClahe, true);
}
void AutoOnBrightPair(benchmark::State& s) {
  runMode(s, Mode::kAuto, false);
}
void AutoOnDarkPair(benchmark::State& s) {
  runMode(s, Mode::kAuto, true);
}

void NoiseAwareDarkPair(benchmark::State& s) {
  runOn(s, Mode::kNoiseAware, pair(true), "dark pair");
}
void NoiseAwareNoisyPair(benchmark::State& s) {
  runOn(s, Mode::kNoiseAware, noisyPair(), "noisy dark pair");
}
void FastCombinedNoisyPair(benchmark::State& s) {
  runOn(s, Mode::kCombined, noisyPair(), "noisy dark pair");
}
void NoiseAwareOnBrightPair(benchmark::State& s) {
  runOn(s, Mode::kNoiseAware, pair(false), "bright pair");
}

void OpenCvClahePair(benchmark::State& state) {
  cv::Ptr<cv::CLAHE> clahe = cv::createCLAHE(4.0, cv::Size(8, 8));
  const StereoImages& in = pair(true);
  cv::Mat o0, o1;
  for (auto _ : state) {
    clahe->apply(in.cam0, o0);
    clahe->apply(in.cam1, o1);
    benchmark::DoNotOptimize(o1.data);
  }
}

double minOf(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

}  // namespace

BENCHMARK(ReferencePair)->Unit(benchmark::kMillisecond)->MinTime(1.0)->ComputeStatistics("min", minOf);
BENCHMARK(FastCombinedPair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
BENCHMARK(FastHomomorphicPair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
BENCHMARK(ClaheOnlyPair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
BENCHMARK(OpenCvClahePair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
BENCHMARK(AutoOnBrightPair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
BENCHMARK(AutoOnDarkPair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
BENCHMARK(NoiseAwareDarkPair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
BENCHMARK(NoiseAwareNoisyPair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
BENCHMARK(FastCombinedNoisyPair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
BENCHMARK(NoiseAwareOnBrightPair)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);

int main(int argc, char** argv) {
  // One core means one thread: OpenCV's pool would otherwise run part of
  // cv::CLAHE on other threads, whose CPU time the benchmark does not see.
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

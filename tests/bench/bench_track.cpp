// Stereo tracker timing per 752x480 stereo frame (enhancement excluded).
//   taskset -c 0 build/bin/bench_track --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Scenes: a textured rotating camera (always available, ~200 features), the
// real EuRoC V1_01 frames of ../shared/data when present (fewer features: a
// low-texture room), and any EuRoC folder in $LMSCKF_TRACK_BENCH_DATASET
// (e.g. a lmsckf_synth clip). Frames are loaded before timing. Counters: features out and stereo-matched per frame.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "common/math.h"
#include "common/test_paths.h"
#include "dataset/euroc_dataset.h"
#include "track/stereo_tracker.h"
#include "track/synthetic_rig.h"

using namespace lmsckf;

namespace {

struct Sequence {
  StereoCalibration calib;
  std::vector<StereoImages> frames;
  std::vector<ImuSample> imu;
};

Sequence rotatingTexture() {
  Sequence s;
  s.calib = test::pinholeRig();
  const cv::Mat tex = test::proceduralTexture(752 + 400, 480 + 300, 5);
  const Eigen::Vector3d w_C(0.1, 0.35, 0.05);  // ~1.2 deg per frame
  const Eigen::Matrix3d R_I_C = s.calib.T_C0_I().rotation().transpose();
  for (int k = 0; k < 40; ++k) {
    const Eigen::Matrix3d R = expSO3(-w_C * (k * 0.05));
    StereoImages st;
    st.t_ns = 1'000'000'000 + k * 50'000'000LL;
    // Render the centre of a larger texture so nothing leaves the image.
    auto warp = [&](const Eigen::Matrix3d& Rk) {
      cv::Mat H = test::rotationHomography(s.calib.cam0.model, Rk);
      cv::Mat shift = (cv::Mat_<double>(3, 3) << 1, 0, -200, 0, 1, -150, 0, 0, 1);
      cv::Mat out;
      cv::warpPerspective(tex, out, H * shift, cv::Size(752, 480), cv::INTER_LINEAR, cv::BORDER_REFLECT);
      return out;
    };
    st.cam0 = warp(R);
    st.cam1 = warp(s.calib.T_C1_C0().rotation() * R);
    s.frames.push_back(st);
  }
  for (int64_t t = 1'000'000'000 - 20'000'000; t <= s.frames.back().t_ns + 10'000'000; t += 5'000'000) {
    ImuSample i;
    i.t_ns = t;
    i.gyro_radps = R_I_C * w_C;
    s.imu.push_back(i);
  }
  return s;
}

Sequence fromDataset(const std::string& dir, size_t max_frames) {
  Sequence s;
  if (dir.empty() || !std::filesystem::is_directory(dir)) return s;
  const EurocDataset ds = EurocDataset::open(dir);
  s.calib = ds.calibration();
  EurocPlayer player(ds);
  EurocPlayer::Event ev;
  while (player.next(ev) && s.frames.size() < max_frames) {
    if (ev.kind == EurocPlayer::Event::Kind::kImu)
      s.imu.push_back(ev.imu);
    else
      s.frames.push_back(ev.stereo);
  }
  return s;
}

Sequence realMicro() {
  const std::string shared = test::sharedDataDir();
  return shared.empty() ? Sequence{} : fromDataset(shared + "/euroc_v101_micro", 90);
}

/// Any EuRoC-layout folder named by $LMSCKF_TRACK_BENCH_DATASET (e.g. a
/// lmsckf_synth clip: translation + rotation with the real EuRoC calibration).
Sequence envDataset() {
  const char* dir = std::getenv("LMSCKF_TRACK_BENCH_DATASET");
  return dir ? fromDataset(dir, 80) : Sequence{};
}

/// Tracker parameters: defaults, or the YAML named by $LMSCKF_TRACK_BENCH_CONFIG.
track::TrackerConfig benchConfig() {
  const char* file = std::getenv("LMSCKF_TRACK_BENCH_CONFIG");
  return file ? track::TrackerConfig::fromYaml(ConfigNode::loadFile(file)) : track::TrackerConfig{};
}

void runSequence(benchmark::State& state, const Sequence& seq) {
  if (seq.frames.empty()) {
    state.SkipWithError("sequence not available");
    return;
  }
  auto tracker = std::make_unique<track::StereoTracker>(seq.calib, benchConfig());
  size_t k = 0, imu_i = 0;
  double features = 0, stereo = 0;
  int64_t n = 0;
  auto feedTo = [&](int64_t t_ns) {
    while (imu_i < seq.imu.size() && seq.imu[imu_i].t_ns <= t_ns) tracker->addImu(seq.imu[imu_i++]);
  };
  for (auto _ : state) {
    if (k == seq.frames.size()) {
      state.PauseTiming();
      tracker = std::make_unique<track::StereoTracker>(seq.calib, benchConfig());
      k = 0;
      imu_i = 0;
      feedTo(seq.frames[0].t_ns);
      tracker->track(seq.frames[k++]);  // first frame: detection only, not timed
      state.ResumeTiming();
    }
    feedTo(seq.frames[k].t_ns);
    const FeatureFrame f = tracker->track(seq.frames[k++]);
    benchmark::DoNotOptimize(f.features.data());
    if (k > 1) {
      features += double(tracker->lastStats().features_out);
      stereo += double(tracker->lastStats().stereo_matched);
      ++n;
    }
  }
  state.counters["features"] = n ? features / double(n) : 0.0;
  state.counters["stereo"] = n ? stereo / double(n) : 0.0;
}

void BM_TrackRotatingTexture(benchmark::State& state) {
  static const Sequence seq = rotatingTexture();
  runSequence(state, seq);
}
void BM_TrackDatasetFromEnv(benchmark::State& state) {
  static const Sequence seq = envDataset();
  runSequence(state, seq);
}
void BM_TrackRealEurocV101(benchmark::State& state) {
  static const Sequence seq = realMicro();
  runSequence(state, seq);
}

}  // namespace

BENCHMARK(BM_TrackRotatingTexture)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK(BM_TrackDatasetFromEnv)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK(BM_TrackRealEurocV101)->Unit(benchmark::kMillisecond)->Iterations(200);

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core: OpenCV's own thread pool would only add switching
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// The in-process pipeline on a short synthetic clip rendered in memory
// (lmsckf::synth::SyntheticWorld, no files): config file, options,
// determinism, timing bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "common/error.h"
#include "pipeline/pipeline.h"
#include "synth/generator.h"

namespace lmsckf::pipeline {
namespace {

struct PipelineRun {
  std::vector<FrameResult> frames;
  std::vector<TimingSummary> timing;
  bool bias_on = false;
  size_t enhance_frames = 0;
};

// 3 s of the builtin "demo" (still for 2 s, then a gentle take-off), dark preset.
const synth::SyntheticWorld& world() {
  static const synth::SyntheticWorld w([] {
    synth::SynthConfig c;
    c.builtin = "demo";
    c.duration_s = 3.0;
    c.difficulty = "difficult";
    c.bright_lead_s = 1.0;
    c.seed = 3;
    c.threads = 1;
    return c;
  }());
  return w;
}

const std::vector<StereoImages>& frames() {
  static const std::vector<StereoImages> f = [] {
    std::vector<StereoImages> out;
    for (size_t k = 0; k < world().frameStamps().size(); ++k) out.push_back(world().renderStereo(k));
    return out;
  }();
  return f;
}

PipelineRun runPipeline(const PipelineConfig& cfg) {
  Pipeline p(world().calibration(), cfg);
  PipelineRun r;
  const std::vector<synth::SynthImuSample>& imu = world().imuSamples();
  size_t i = 0;
  for (const StereoImages& st : frames()) {
    while (i < imu.size() && imu[i].imu.t_ns <= st.t_ns) p.addImu(imu[i++].imu);  // same stamp: IMU first
    r.frames.push_back(p.addStereo(st));
    r.enhance_frames += r.frames.back().enhanced ? 1 : 0;
  }
  r.timing = p.timing();
  r.bias_on = p.biasCorrector() != nullptr;
  return r;
}

TEST(PipelineConfig, ReadsTheRepositoryFileAndRejectsUnknownKeys) {
  const PipelineConfig c =
      PipelineConfig::fromYamlFile(std::string(LMSCKF_SOURCE_DIR) + "/launch_cfg/params/pipeline.yaml");
  EXPECT_TRUE(c.enhance);
  EXPECT_TRUE(c.bias_correction);
  EXPECT_THROW(PipelineConfig::fromYaml(ConfigNode::parse("pipelin: {enhance: false}")), ConfigError);
  EXPECT_THROW(PipelineConfig::fromYaml(ConfigNode::parse("pipeline: {enhanc: false}")), ConfigError);
  EXPECT_THROW(PipelineConfig::fromYaml(ConfigNode::parse("msckf: {no_such_key: 1}")), ConfigError);
  const PipelineConfig off =
      PipelineConfig::fromYaml(ConfigNode::parse("pipeline: {enhance: false, bias_correction: false}"));
  EXPECT_FALSE(off.enhance);
  EXPECT_FALSE(off.bias_correction);
}

TEST(Pipeline, DeterministicAndTimedPerFrame) {
  const PipelineConfig cfg;
  const PipelineRun a = runPipeline(cfg);
  const PipelineRun b = runPipeline(cfg);
  ASSERT_EQ(a.frames.size(), frames().size());
  ASSERT_EQ(a.frames.size(), b.frames.size());
  size_t poses = 0;
  for (size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].features, b.frames[k].features) << k;
    ASSERT_EQ(a.frames[k].odometry.has_value(), b.frames[k].odometry.has_value()) << k;
    if (!a.frames[k].odometry) continue;
    ++poses;
    EXPECT_TRUE(a.frames[k].odometry->p_W_B.allFinite());
    EXPECT_EQ(a.frames[k].odometry->p_W_B, b.frames[k].odometry->p_W_B) << k;  // bit-identical
    EXPECT_EQ(a.frames[k].odometry->q_W_B_hamilton.coeffs(), b.frames[k].odometry->q_W_B_hamilton.coeffs()) << k;
  }
  std::cout << "poses " << poses << " of " << a.frames.size() << ", enhanced frames " << a.enhance_frames << "\n";
  EXPECT_GT(poses, 20u);  // the demo clip is still for 2 s: the backend initializes and then tracks
  EXPECT_GT(std::max_element(a.frames.begin(), a.frames.end(),
                             [](const FrameResult& x, const FrameResult& y) { return x.features < y.features; })
                ->features,
            20u);
  ASSERT_EQ(a.timing.size(), 5u);
  EXPECT_EQ(a.timing[4].stage, "pipeline");
  for (const TimingSummary& t : a.timing) {
    EXPECT_EQ(t.frames, frames().size()) << t.stage;
    EXPECT_GE(t.cpu_p99_ms, t.cpu_mean_ms * 0.999) << t.stage;
  }
  EXPECT_GT(a.timing[2].cpu_mean_ms, 0.0);  // tracking costs something
  EXPECT_NEAR(a.timing[4].cpu_total_ms,
              a.timing[0].cpu_total_ms + a.timing[1].cpu_total_ms + a.timing[2].cpu_total_ms + a.timing[3].cpu_total_ms,
              1e-6);
}

TEST(Pipeline, OptionsSwitchStagesOff) {
  PipelineConfig cfg;
  cfg.enhance = false;
  cfg.bias_correction = false;
  const PipelineRun r = runPipeline(cfg);
  EXPECT_FALSE(r.bias_on);
  EXPECT_EQ(r.enhance_frames, 0u);
  EXPECT_EQ(r.timing[0].cpu_total_ms, 0.0);  // no enhancer ran
  EXPECT_EQ(r.timing[1].cpu_total_ms, 0.0);  // no bias corrector ran
}

}  // namespace
}  // namespace lmsckf::pipeline

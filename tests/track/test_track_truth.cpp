// The tracker against the true geometry of a lmsckf_synth sequence (the
// issue's accuracy targets, measured in CI): the synthetic difficult demo
// clip of docs/tracker.md (seed 3, 12 s, a dark episode at light 0.048),
// rendered in memory, tracked raw and after the enhancer, every track checked
// by the same SynthTruthChecker that `lmsckf_track --synth-truth` uses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "common/config.h"
#include "enhance/stereo_enhancer.h"
#include "synth/generator.h"
#include "synth/truth_checker.h"
#include "track/stereo_tracker.h"

namespace {

using lmsckf::synth::SynthTruthChecker;
using lmsckf::track::StereoTracker;
using lmsckf::track::TrackerConfig;

struct Totals {
  long obs = 0, bad0 = 0, stereo = 0, bad1 = 0;
  int min_stereo_lit = 1 << 30;  ///< over frames with light >= 0.05 (after the first)
  long dark_stereo = 0;          ///< stereo matches summed over frames with light < 0.3
  void add(const lmsckf::synth::TruthFrameStats& t, const lmsckf::track::TrackerStats& s) {
    obs += t.observations, bad0 += t.bad_cam0, stereo += t.stereo, bad1 += t.bad_cam1;
    if (s.frame_index > 0 && t.light >= 0.05) min_stereo_lit = std::min(min_stereo_lit, s.stereo_matched);
    if (t.light < 0.3) dark_stereo += s.stereo_matched;
  }
  double share0() const { return double(bad0) / double(std::max(1L, obs)); }
  double share1() const { return double(bad1) / double(std::max(1L, stereo)); }
};

lmsckf::synth::SynthConfig demoClip() {
  return lmsckf::synth::SynthConfig::fromYaml(
      lmsckf::ConfigNode::parse("builtin: demo\ndifficulty: difficult\nduration_s: 12\nseed: 3\nthreads: 2\n"));
}

}  // namespace

TEST(TrackerTruth, DifficultClipOutliersBelowOnePercentAndDarkEpisodeKeepsMatches) {
  const lmsckf::synth::SynthConfig cfg = demoClip();
  const lmsckf::synth::SyntheticWorld world(cfg);
  const TrackerConfig tcfg =
      TrackerConfig::fromYaml(lmsckf::ConfigNode::loadFile(LMSCKF_SOURCE_DIR "/launch_cfg/params/tracker.yaml"));
  lmsckf::enhance::StereoEnhancer enhancer(lmsckf::enhance::EnhanceConfig::fromYaml(
      lmsckf::ConfigNode::loadFile(LMSCKF_SOURCE_DIR "/launch_cfg/params/enhance.yaml")));
  StereoTracker raw(world.calibration(), tcfg), enh(world.calibration(), tcfg);
  SynthTruthChecker truth_raw(cfg, 2.0), truth_enh(cfg, 2.0);
  Totals t_raw, t_enh;
  const auto& imu = world.imuSamples();
  size_t next_imu = 0;
  const size_t frames = world.frameStamps().size();
  ASSERT_GE(frames, 240u);
  int dark_frames = 0;
  for (size_t k = 0; k < frames; ++k) {
    const lmsckf::StereoImages st = world.renderStereo(k);
    for (; next_imu < imu.size() && imu[next_imu].imu.t_ns <= st.t_ns; ++next_imu) {
      raw.addImu(imu[next_imu].imu);
      enh.addImu(imu[next_imu].imu);
    }
    const lmsckf::FeatureFrame f_raw = raw.track(st);
    t_raw.add(truth_raw.check(f_raw), raw.lastStats());
    const lmsckf::FeatureFrame f_enh = enh.track(enhancer.process(st));
    t_enh.add(truth_enh.check(f_enh), enh.lastStats());
    dark_frames += world.illumination(k) < 0.1;
  }
  for (const auto& [name, t] : {std::pair<const char*, const Totals&>{"raw", t_raw}, {"enhanced", t_enh}})
    std::printf(
        "%s: cam0 %ld/%ld = %.2f %%, cam1 %ld/%ld = %.2f %%, dark stereo sum %ld, min stereo (light >= 0.05) %d\n",
        name, t.bad0, t.obs, 100.0 * t.share0(), t.bad1, t.stereo, 100.0 * t.share1(), t.dark_stereo, t.min_stereo_lit);
  ASSERT_GT(dark_frames, 50);  // the clip has its dark plateau
  ASSERT_GT(t_raw.obs, 15000);
  ASSERT_GT(t_enh.obs, 20000);
  // Outlier share after rejection, reprojection > 2 px against the true point.
  EXPECT_LT(t_raw.share0(), 0.01) << t_raw.bad0 << " of " << t_raw.obs;
  EXPECT_LT(t_raw.share1(), 0.01) << t_raw.bad1 << " of " << t_raw.stereo;
  EXPECT_LT(t_enh.share0(), 0.01) << t_enh.bad0 << " of " << t_enh.obs;
  EXPECT_LT(t_enh.share1(), 0.01) << t_enh.bad1 << " of " << t_enh.stereo;
  // Per track (a track is one 3D point): RMS reprojection error > 2 px.
  for (const auto& [name, checker] :
       {std::pair<const char*, const SynthTruthChecker&>{"raw", truth_raw}, {"enhanced", truth_enh}}) {
    const lmsckf::synth::TruthTrackSummary ts = checker.trackSummary();
    std::printf("%s: %d tracks, RMS > 2 px %d (%.2f %%), some observation > 2 px %d (%.2f %%)\n", name, ts.tracks,
                ts.rms_bad, 100.0 * ts.rms_bad / std::max(1, ts.tracks), ts.any_bad,
                100.0 * ts.any_bad / std::max(1, ts.tracks));
    ASSERT_GT(ts.tracks, 1000) << name;
    EXPECT_LT(double(ts.rms_bad), 0.01 * ts.tracks) << name;
    EXPECT_LE(ts.rms_bad, ts.any_bad) << name;
  }
  // Dark episode: enhancement gives >= 3x the stereo matches, >= 30 per frame while light >= 0.05.
  EXPECT_GE(double(t_enh.dark_stereo), 3.0 * double(t_raw.dark_stereo))
      << t_enh.dark_stereo << " vs " << t_raw.dark_stereo;
  EXPECT_GE(t_enh.min_stereo_lit, 30);
}

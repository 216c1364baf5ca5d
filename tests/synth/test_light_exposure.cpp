// Light profiles (dark preset, staircase), auto-exposure (lag, gain steps),
// sensor profiles (determinism, family rule) and their configuration.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>

#include "common/error.h"
#include "synth/auto_exposure.h"
#include "synth/generator.h"
#include "synth/sensor_profile.h"

namespace lmsckf::synth {
namespace {
namespace fs = std::filesystem;

TEST(SynthLight, DarkPresetHasLongDeepPlateausAndSlowRamps) {
  const LightPreset p = LightPreset::forDifficulty("dark");
  const LightProfile l(p, 120.0, 2.0, 3);
  ASSERT_GE(l.episodes().size(), 3u);
  for (const DarkEpisode& e : l.episodes()) {
    EXPECT_GE(e.plateau_s, 10.0);
    EXPECT_GE(e.ramp_s, 2.0);
    EXPECT_GE(e.level, 0.03);
    EXPECT_LE(e.level, 0.08);
    EXPECT_NEAR(l.factor(e.start_s + e.ramp_s + 0.5 * e.plateau_s), e.level, 1e-12);
  }
  EXPECT_GE(l.episodes().front().start_s, 2.0);
  double lowest = 1.0;
  for (const DarkEpisode& e : l.episodes()) lowest = std::min(lowest, e.level);
  EXPECT_LT(lowest, 0.05);
}

TEST(SynthLight, StaircaseHoldsEachLevelForItsStep) {
  LightStaircase s;
  s.levels = {1.0, 0.5, 0.3, 0.2, 0.1, 0.06, 0.03};
  s.step_s = 6.0;
  s.ramp_s = 0.5;
  const LightProfile l(s);
  EXPECT_EQ(l.base(), 1.0);
  for (size_t i = 0; i < s.levels.size(); ++i) {
    for (double into : {0.5, 3.0, 5.99}) EXPECT_DOUBLE_EQ(l.factor(6.0 * i + into), s.levels[i]) << i << " " << into;
    if (i > 0) {  // inside the ramp: between the two levels, geometric mean half-way
      const double mid = l.factor(6.0 * i + 0.25);
      EXPECT_NEAR(mid, std::sqrt(s.levels[i - 1] * s.levels[i]), 1e-9);
    }
  }
  EXPECT_DOUBLE_EQ(l.factor(100.0), 0.03);  // the last level to the end
}

TEST(SynthAutoExposure, StepResponseHasTheConfiguredDelayAndLag) {
  AutoExposureConfig ae;
  ae.target_mean_dn = 100.0;
  ae.tau_s = 0.3;
  ae.delay_frames = 2;
  ae.gain_steps = {1.0, 2.0, 4.0};
  const double black = 4.0, dt = 0.05, cap = 10.0;
  const size_t step = 40;
  // Light drops 8x at frame `step`; mean grey is black + light x exposure x gain.
  auto mean = [&](size_t k, const FrameExposure& x) {
    return std::min(255.0, black + (k < step ? 19.2 : 2.4) * x.exposure_ms * x.gain);
  };
  const std::vector<FrameExposure> e = runAutoExposure(ae, 5.0, cap, black, dt, 120, mean);
  auto product = [&](size_t k) { return e[k].exposure_ms * e[k].gain; };
  EXPECT_NEAR(product(0), 5.0, 1e-6);         // converged: 4 + 19.2 x 5 = 100
  EXPECT_NEAR(product(step + 1), 5.0, 1e-6);  // the controller has not seen the dark frame yet
  // From frame step + delay the log-product follows 1 - exp(-t / tau).
  for (size_t m : {1, 3, 6, 12}) {
    const size_t k = step + ae.delay_frames - 1 + m;
    const double progress = std::log(product(k) / 5.0) / std::log(8.0);
    EXPECT_NEAR(progress, 1.0 - std::exp(-static_cast<double>(m) * dt / ae.tau_s), 1e-6) << m;
  }
  EXPECT_NEAR(mean(119, e[119]), 100.0, 0.5);  // back on target
  // Exposure first, then gain in steps: gain above 1 only with the exposure beyond what the lower step allows.
  EXPECT_NEAR(e[119].gain, 4.0, 1e-12);
  EXPECT_NEAR(e[119].exposure_ms, 10.0, 1e-3);
  for (const FrameExposure& x : e) {
    EXPECT_TRUE(x.gain == 1.0 || x.gain == 2.0 || x.gain == 4.0);
    EXPECT_LE(x.exposure_ms, cap + 1e-9);
    if (x.gain > 1.0) {
      EXPECT_GT(x.exposure_ms * x.gain / (x.gain / 2.0), cap);
    }
  }
}

TEST(SynthAutoExposure, SplitsTheProductIntoExposureThenGain) {
  AutoExposureConfig ae;
  ae.gain_steps = {1.0, 2.0, 3.0, 4.0};
  const FrameExposure a = splitExposure(ae, 20.0, 15.0), b = splitExposure(ae, 20.0, 50.0),
                      c = splitExposure(ae, 20.0, 500.0);
  EXPECT_DOUBLE_EQ(a.gain, 1.0);
  EXPECT_DOUBLE_EQ(a.exposure_ms, 15.0);
  EXPECT_DOUBLE_EQ(b.gain, 3.0);
  EXPECT_NEAR(b.exposure_ms, 50.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.gain, 4.0);
  EXPECT_DOUBLE_EQ(c.exposure_ms, 20.0);
}

SynthConfig profileClip(const std::string& profile, uint64_t seed) {
  SynthConfig c = SynthConfig::fromYaml(ConfigNode(), profile);
  c.builtin = "demo";  // still for its first 2 s: only the light changes what the camera meters
  c.duration_s = 1.9;
  c.seed = seed;
  c.light.levels = {1.0, 0.4};  // 2.5x darker: within both profiles' auto-exposure headroom
  c.light.step_s = 0.8;
  c.light.ramp_s = 0.0;
  return c;
}

TEST(SynthAutoExposure, WorldFollowsALightStepWithTheProfilesLag) {
  for (const std::string profile : {"mt9v034", "heldout"}) {
    const SyntheticWorld w(profileClip(profile, 3));
    const AutoExposureConfig& ae = w.config().sensor.ae;
    const size_t step = 16;  // 0.8 s at 20 Hz
    ASSERT_DOUBLE_EQ(w.illumination(step - 1), 1.0);
    ASSERT_DOUBLE_EQ(w.illumination(step), 0.4);
    auto product = [&](size_t k) { return w.exposureMs(k) * w.gain(k); };
    const double before = product(step + ae.delay_frames - 1);
    EXPECT_NEAR(before, product(0), 1e-3 * product(0)) << profile;
    const size_t m = static_cast<size_t>(std::lround(ae.tau_s / 0.05));
    const double progress = std::log(product(step + ae.delay_frames - 1 + m) / before) / std::log(1.0 / 0.4);
    EXPECT_NEAR(progress, 1.0 - std::exp(-static_cast<double>(m) * 0.05 / ae.tau_s), 0.03) << profile;
    // Bright: the exposure the target needs at unit gain; dark: gain raised once the exposure is capped.
    EXPECT_DOUBLE_EQ(w.gain(0), 1.0);
    const size_t last = w.frameStamps().size() - 1;
    EXPECT_GT(w.gain(last), 1.0) << profile;
    const auto& steps = ae.gain_steps;
    const double lower = *(std::find(steps.begin(), steps.end(), w.gain(last)) - 1);
    EXPECT_GT(product(last) / lower, w.config().sensor.max_exposure_ms) << profile;  // would not fit one step lower
    EXPECT_GT(w.subframes(last), w.subframes(0)) << profile;  // longer exposure, more motion blur
  }
}

TEST(SynthSensorProfile, FramesAreDeterministicPerSeedAndFamiliesDiffer) {
  SynthConfig c = profileClip("mt9v034", 7);
  c.duration_s = 0.5;
  c.light.levels = {0.1};
  c.blur = false;  // one render per frame: blur is not what this test is about
  const SyntheticWorld w(c), w2(c);
  const StereoImages late = w.renderStereo(6), early = w.renderStereo(2);
  const StereoImages again = w2.renderStereo(6);  // another world, other render order
  EXPECT_EQ(cv::norm(late.cam0, again.cam0, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(late.cam1, again.cam1, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(late.cam0, early.cam0, cv::NORM_L1), 0.0);
  // Fixed patterns: the same for the seed, different between the two cameras and seeds.
  EXPECT_EQ(cv::norm(w.fixedPattern(0).dsnu_e, w2.fixedPattern(0).dsnu_e, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(w.fixedPattern(0).dsnu_e, w.fixedPattern(1).dsnu_e, cv::NORM_L1), 0.0);
  c.seed = 8;
  const SyntheticWorld w3(c);
  EXPECT_GT(cv::norm(w.fixedPattern(0).dsnu_e, w3.fixedPattern(0).dsnu_e, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(late.cam0, w3.renderStereo(6).cam0, cv::NORM_L1), 0.0);

  // The held-out camera is noisier in the same light: a lower temporal SNR in a dark frame.
  SynthConfig h = profileClip("heldout", 1007);
  h.duration_s = 0.5;
  h.light.levels = {0.1};
  h.blur = false;
  const SyntheticWorld wh(h);
  auto temporalSnr = [](const SyntheticWorld& world) {
    const cv::Mat a = world.renderStereo(5).cam0, b = world.renderStereo(6).cam0;  // the demo is still
    cv::Mat d;
    cv::subtract(a, b, d, cv::noArray(), CV_32F);
    cv::Scalar m, s;
    cv::meanStdDev(d, m, s);
    const double signal = 0.5 * (cv::mean(a)[0] + cv::mean(b)[0]) - world.config().sensor.black_level_dn;
    return signal / (s[0] / std::sqrt(2.0));
  };
  EXPECT_LT(temporalSnr(wh), 0.85 * temporalSnr(w));
}

TEST(SynthSensorProfile, ProfilesDifferInEveryNoiseConstantAndAutoExposure) {
  SensorConfig a, b;
  bool blur = false;
  applySensorProfile("mt9v034", a, blur);
  EXPECT_TRUE(blur);
  applySensorProfile("heldout", b, blur);
  EXPECT_EQ(a.model, "emva1288");
  EXPECT_EQ(b.model, "emva1288");
  EXPECT_NE(a.full_well_e, b.full_well_e);
  EXPECT_GT(b.read_noise_e, a.read_noise_e);
  EXPECT_GT(b.row_noise_e, a.row_noise_e);
  EXPECT_GT(b.prnu, a.prnu);
  EXPECT_NE(a.dark_current_eps, b.dark_current_eps);
  EXPECT_NE(a.ae.tau_s, b.ae.tau_s);
  EXPECT_NE(a.ae.delay_frames, b.ae.delay_frames);
  EXPECT_NE(a.ae.gain_steps, b.ae.gain_steps);
  EXPECT_THROW(applySensorProfile("imx", a, blur), ConfigError);
}

TEST(SynthSensorProfile, FamilyRuleWarnings) {
  SynthConfig t = SynthConfig::fromYaml(ConfigNode(), "mt9v034");
  t.seed = 5;
  EXPECT_TRUE(t.familyWarnings().empty());
  t.seed = 1000;
  ASSERT_EQ(t.familyWarnings().size(), 1u);
  EXPECT_NE(t.familyWarnings()[0].find("seed 1000"), std::string::npos);
  SynthConfig h = SynthConfig::fromYaml(ConfigNode(), "heldout");
  h.seed = 12;  // a tuning seed, and the repository's textures (none held out)
  EXPECT_EQ(h.familyWarnings().size(), 3u);
  EXPECT_TRUE(SynthConfig().familyWarnings().empty());  // no profile, no rule
}

TEST(SynthSensorProfile, ShippedFamilyFilesFollowTheRule) {
  const std::string dir = std::string(LMSCKF_SOURCE_DIR) + "/launch_cfg/params/";
  for (const std::string name :
       {"synth_mt9v034_dark", "synth_heldout_dark", "synth_sweep_mt9v034", "synth_sweep_heldout",
        "synth_sweep_mt9v034_aelocked", "synth_sweep_mt9v034_aelocked_gain4", "synth_sweep_mt9v034_aelocked_striped",
        "synth_sweep_heldout_aelocked"}) {
    const SynthConfig c = SynthConfig::fromYaml(ConfigNode::loadFile(dir + name + ".yaml"));
    EXPECT_EQ(c.sensor.model, "emva1288") << name;
    EXPECT_TRUE(c.blur) << name;
    const bool report = name.find("heldout") != std::string::npos;
    EXPECT_EQ(profileFamily(c.sensor_profile), report ? "report" : "tuning") << name;
    EXPECT_EQ(c.seed >= 1000, report) << name;
    // Held-out files name only held-out photographs; tuning files keep the repository's textures.
    if (report) {
      size_t entries = 0;
      for (size_t b = 0; b < c.textures_dir.size();) {
        const size_t e = std::min(c.textures_dir.find(':', b), c.textures_dir.size());
        const std::string file = fs::path(c.textures_dir.substr(b, e - b)).filename().string();
        EXPECT_NE(std::find(heldoutTextureNames().begin(), heldoutTextureNames().end(), file),
                  heldoutTextureNames().end())
            << file;
        ++entries, b = e + 1;
      }
      EXPECT_EQ(entries, heldoutTextureNames().size()) << name;
    } else {
      EXPECT_TRUE(c.textures_dir.empty()) << name;
    }
    if (name.find("sweep") != std::string::npos) {
      EXPECT_EQ(c.light.levels.size(), 7u) << name;
      EXPECT_DOUBLE_EQ(c.light.levels.back(), 0.03) << name;
    } else {
      EXPECT_EQ(c.difficulty, "dark") << name;
    }
  }
}

TEST(SynthSensorProfile, ConfigErrorsNameTheKey) {
  auto message = [](const std::string& yaml) {
    try {
      SynthConfig::fromYaml(ConfigNode::parse(yaml));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("sensor: {prnu: 0.01}\n").find("sensor.prnu"), std::string::npos);  // legacy ignores it
  EXPECT_NE(message("sensor: {model: emva}\n").find("sensor.model"), std::string::npos);
  EXPECT_NE(message("sensor: {model: emva1288, prnu: 0.9}\n").find("sensor.prnu"), std::string::npos);
  EXPECT_NE(message("sensor: {model: emva1288, ae: {gain_steps: [2, 1]}}\n").find("sensor.ae.gain_steps"),
            std::string::npos);
  EXPECT_NE(message("sensor: {model: emva1288, ae: {lag_s: 1}}\n").find("sensor.ae.lag_s"), std::string::npos);
  EXPECT_NE(message("sensor_profile: imx\n").find("sensor_profile"), std::string::npos);
  EXPECT_NE(message("light: {staircase: [1, -0.5]}\n").find("light.staircase"), std::string::npos);
  EXPECT_NE(message("light: {step_s: 0}\n").find("light.step_s"), std::string::npos);
  EXPECT_NE(message("difficulty: darker\n").find("difficulty"), std::string::npos);
  // A profile's values are defaults: keys beside it override them.
  const SynthConfig c = SynthConfig::fromYaml(ConfigNode::parse(
      "sensor_profile: heldout\nsensor: {read_noise_e: 3, ae: {tau_s: 0}}\nlight: {staircase: [1, 0.1], step_s: 2}\n"));
  EXPECT_EQ(c.sensor.model, "emva1288");
  EXPECT_DOUBLE_EQ(c.sensor.read_noise_e, 3.0);
  EXPECT_DOUBLE_EQ(c.sensor.ae.tau_s, 0.0);
  EXPECT_DOUBLE_EQ(c.sensor.prnu, 0.025);
  EXPECT_EQ(c.light.levels.size(), 2u);
}

TEST(SynthSensorProfile, GeneratorWritesTheExposureOfEveryFrame) {
  SynthConfig c = profileClip("heldout", 1001);
  c.duration_s = 0.1;
  c.light.levels = {0.01};
  const fs::path out = fs::temp_directory_path() / ("lmsckf_test_synth_exposure_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const GenerateSummary s = generate(c, out.string());
  std::ifstream f(out / "mav0/exposure.csv");
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "#timestamp [ns],exposure_ms,analog_gain,illumination_factor,subframes");
  size_t rows = 0;
  while (std::getline(f, line)) {
    double exposure = 0, gain = 0, light = 0;
    int sub = 0;
    long long t = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lld,%lf,%lf,%lf,%d", &t, &exposure, &gain, &light, &sub), 5) << line;
    EXPECT_NEAR(exposure, 8.0, 1e-3);  // 1 % light: exposure at the cap ...
    EXPECT_NEAR(gain, 2.0, 1e-3);      // ... and the top gain step
    EXPECT_NEAR(light, 0.01, 1e-6);
    EXPECT_EQ(sub, 2);  // 8 ms / 5 ms nominal, rounded
    ++rows;
  }
  EXPECT_EQ(rows, s.frames);
  fs::remove_all(out);
}

}  // namespace
}  // namespace lmsckf::synth

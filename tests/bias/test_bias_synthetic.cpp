// Synthetic sequences from lmsckf_synth (in memory: IMU only, no rendering)
// with the true, randomly walking gyro bias of every sample.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "bias/bias_evaluation.h"
#include "bias/gyro_bias_corrector.h"
#include "common/test_paths.h"
#include "synth/generator.h"
#include "synth/synth_config.h"

using namespace lmsckf;
using namespace lmsckf::bias;

namespace {
struct SynthRun {
  BiasEvaluation ev;
  double gate_duty = 0, static_duty = 0;
};

// The synthetic IMU has white noise at the datasheet density and no rotor
// vibration: the filter runs with gyro_noise_scale 1 (the real-data default
// of 20 models the EuRoC vibration, docs/bias.md).
GyroBiasConfig synthConfig() {
  GyroBiasConfig c;
  c.gyro_noise_scale = 1.0;
  return c;
}

SynthRun runSynthetic(const synth::SynthConfig& scfg, const GyroBiasConfig& cfg, double after_s) {
  const synth::SyntheticWorld world(scfg);
  // The filter is told the sensor's specification (as sensor.yaml would).
  ImuCalibration imu = world.calibration().imu;
  imu.gyro_noise_density = scfg.imu.gyro_noise_density;
  imu.gyro_random_walk = scfg.imu.gyro_random_walk;
  GyroBiasCorrector c(cfg, imu);
  std::vector<BiasTrackPoint> track;
  GroundTruth gt;
  gt.has_velocity_and_biases = true;
  Eigen::Vector3d true_rate_at_rest = Eigen::Vector3d::Zero();
  int n_rest = 0;
  for (const auto& s : world.imuSamples()) {
    c.addImu(s.imu);
    if (c.lastWasStatic()) {
      true_rate_at_rest += world.trajectory().evaluate(world.toSeconds(s.imu.t_ns)).w_B_radps;
      ++n_rest;
    }
    track.push_back({s.imu.t_ns, c.estimate().bias_radps, Eigen::Vector3d::Zero()});
    GroundTruthSample g;
    g.t_ns = s.imu.t_ns;
    g.gyro_bias_radps = s.gyro_bias_radps;
    gt.samples.push_back(g);
  }
  if (n_rest) {
    const Eigen::Vector3d m = true_rate_at_rest / n_rest;
    std::printf("  mean true rate while detected at rest: (%.5f, %.5f, %.5f) rad/s\n", m.x(), m.y(), m.z());
  }
  SynthRun r;
  r.ev = evaluateBiasTrack(track, gt, after_s, 2e-3);
  r.gate_duty = c.counters().gateDutyCycle();
  r.static_duty = c.counters().staticDutyCycle();
  std::printf(
      "  RMSE t>=%.0fs (%.5f, %.5f, %.5f)  max (%.5f, %.5f, %.5f)  converge<2e-3 (%.1f, %.1f, %.1f) s  gate %.2f "
      "static %.2f\n",
      after_s, r.ev.rmse_after_t.x(), r.ev.rmse_after_t.y(), r.ev.rmse_after_t.z(), r.ev.max_abs_after_t.x(),
      r.ev.max_abs_after_t.y(), r.ev.max_abs_after_t.z(), r.ev.converge_time_s.x(), r.ev.converge_time_s.y(),
      r.ev.converge_time_s.z(), r.gate_duty, r.static_duty);
  return r;
}
}  // namespace

TEST(BiasSynthetic, BuiltinDemoDifficultBelow2e3) {
  // "demo": 2 s still, then take-off and a slow wander (no file needed);
  // the synthetic bias random-walks at the EuRoC datasheet density.
  synth::SynthConfig s;
  s.builtin = "demo";
  s.duration_s = 40.0;
  s.difficulty = "difficult";
  s.seed = 3;
  const SynthRun r = runSynthetic(s, synthConfig(), 2.0);
  for (int a = 0; a < 3; ++a) EXPECT_LT(r.ev.rmse_after_t(a), 2e-3) << "axis " << a;
  EXPECT_GT(r.static_duty, 0.0);
}

TEST(BiasSynthetic, TenfoldBiasWalkStressIsReportedNotGated) {
  // 10x the datasheet random walk: the component along gravity cannot be
  // tracked in level flight (unobservable), so only a loose bound holds.
  // The numbers printed here are quoted in docs/bias.md.
  synth::SynthConfig s;
  s.builtin = "demo";
  s.duration_s = 40.0;
  s.difficulty = "difficult";
  s.imu.gyro_random_walk *= 10.0;
  s.seed = 3;
  const SynthRun r = runSynthetic(s, synthConfig(), 2.0);
  for (int a = 0; a < 3; ++a) EXPECT_LT(r.ev.rmse_after_t(a), 4e-3) << "axis " << a;
}

TEST(BiasSynthetic, RealV202MotionDifficultReported) {
  // Real V2_02 motion (spline through its ground truth), difficult light,
  // datasheet bias walk. Known miss of the 2e-3 target on y (docs/bias.md):
  // the trajectory starts with a slow turn (true rate ~0.016 rad/s) that the
  // zero-rate detector takes for rest, so the loose bound here only guards
  // against divergence; the printed numbers are quoted in docs/bias.md.
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  synth::SynthConfig s;
  s.traj_file = shared + "/euroc_groundtruth/V2_02_medium.txt";
  s.duration_s = 60.0;
  s.difficulty = "difficult";
  s.seed = 5;
  const SynthRun r = runSynthetic(s, synthConfig(), 5.0);
  for (int a = 0; a < 3; ++a) EXPECT_LT(r.ev.rmse_after_t(a), 4e-3) << "axis " << a;
  GyroBiasConfig no_rest = synthConfig();
  no_rest.static_update = false;
  std::printf("  without the zero-rate update:\n");
  runSynthetic(s, no_rest, 5.0);
}

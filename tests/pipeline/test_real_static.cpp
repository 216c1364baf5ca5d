// The whole pipeline on real EuRoC data: the first 95 frames of V1_01, MAV
// standing on the floor with its rotors' vibration. The backend must
// initialize from the still window and stay within 2 cm of where it started
// (mean over seven tracker RANSAC seeds).
#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "common/test_paths.h"
#include "dataset/euroc_dataset.h"
#include "pipeline/pipeline.h"

namespace lmsckf::pipeline {
namespace {

struct StaticRun {
  bool initialized = false;
  int poses = 0, divergences = 0;
  double max_drift_m = 0.0;
  std::string message;
};

StaticRun runStatic(const EurocDataset& ds, uint32_t ransac_seed) {
  PipelineConfig cfg =
      PipelineConfig::fromYamlFile(std::string(LMSCKF_SOURCE_DIR) + "/launch_cfg/params/pipeline.yaml");
  cfg.tracker.ransac.seed = ransac_seed;
  Pipeline pipe(ds.calibration(), cfg);
  EurocPlayer::Options o;
  o.end_ns = ds.cam0().back().t_ns;  // the IMU goes on for 145 s; the images stop at 4.7 s
  EurocPlayer player(ds, o);
  EurocPlayer::Event e;
  std::optional<Eigen::Vector3d> p0;
  StaticRun run;
  while (player.next(e)) {
    if (e.kind == EurocPlayer::Event::Kind::kImu) {
      pipe.addImu(e.imu);
      continue;
    }
    const FrameResult r = pipe.addStereo(e.stereo);
    if (!r.odometry) continue;
    ++run.poses;
    if (!p0) p0 = r.odometry->p_W_B;
    run.max_drift_m = std::max(run.max_drift_m, (r.odometry->p_W_B - *p0).norm());
  }
  run.initialized = pipe.backendStatus().initialized;
  run.divergences = pipe.backendStatus().divergences;
  run.message = pipe.backendStatus().message;
  return run;
}

// The drift of one run depends on the tracker's RANSAC draws by several millimetres (1.1-2.4 cm over seeds
// measured, docs/evaluation.md): the bound holds for the mean over seven seeds, and every seed stays below 3 cm.
TEST(PipelineRealData, StaticV101StaysWithinTwoCentimetres) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const EurocDataset ds = EurocDataset::open(shared + "/euroc_v101_micro");
  double sum_m = 0.0;
  const std::vector<uint32_t> seeds = {12345, 1, 2, 3, 4, 5, 6};
  for (const uint32_t seed : seeds) {
    const StaticRun r = runStatic(ds, seed);
    EXPECT_TRUE(r.initialized) << "seed " << seed << ": " << r.message;
    EXPECT_GE(r.poses, 70) << "seed " << seed;  // initialized within ~1 s of the 4.7 s
    EXPECT_EQ(r.divergences, 0) << "seed " << seed;
    EXPECT_LT(r.max_drift_m, 0.03) << "seed " << seed;
    std::printf("real V1_01 static, RANSAC seed %u: %d poses, max drift from the first pose %.4f m\n", seed, r.poses,
                r.max_drift_m);
    sum_m += r.max_drift_m;
  }
  const double mean_m = sum_m / double(seeds.size());
  std::printf("real V1_01 static: mean max drift over %zu seeds %.4f m\n", seeds.size(), mean_m);
  EXPECT_LT(mean_m, 0.02);
}

}  // namespace
}  // namespace lmsckf::pipeline

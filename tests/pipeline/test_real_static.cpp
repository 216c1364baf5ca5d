// The whole pipeline on real EuRoC data: the first 95 frames of V1_01, MAV
// standing on the floor with its rotors' vibration. The backend must
// initialize from the still window and stay within 2 cm of where it started.
#include <gtest/gtest.h>

#include "common/test_paths.h"
#include "dataset/euroc_dataset.h"
#include "pipeline/pipeline.h"

namespace lmsckf::pipeline {
namespace {

TEST(PipelineRealData, StaticV101StaysWithinTwoCentimetres) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const EurocDataset ds = EurocDataset::open(shared + "/euroc_v101_micro");
  const PipelineConfig cfg =
      PipelineConfig::fromYamlFile(std::string(LMSCKF_SOURCE_DIR) + "/launch_cfg/params/pipeline.yaml");
  Pipeline pipe(ds.calibration(), cfg);
  EurocPlayer::Options o;
  o.end_ns = ds.cam0().back().t_ns;  // the IMU goes on for 145 s; the images stop at 4.7 s
  EurocPlayer player(ds, o);
  EurocPlayer::Event e;
  std::optional<Eigen::Vector3d> p0;
  double max_drift_m = 0.0;
  int poses = 0;
  while (player.next(e)) {
    if (e.kind == EurocPlayer::Event::Kind::kImu) {
      pipe.addImu(e.imu);
      continue;
    }
    const FrameResult r = pipe.addStereo(e.stereo);
    if (!r.odometry) continue;
    ++poses;
    if (!p0) p0 = r.odometry->p_W_B;
    max_drift_m = std::max(max_drift_m, (r.odometry->p_W_B - *p0).norm());
  }
  EXPECT_TRUE(pipe.backendStatus().initialized) << pipe.backendStatus().message;
  EXPECT_GE(poses, 70);  // initialized within ~1 s of the 4.7 s
  EXPECT_LT(max_drift_m, 0.02);
  EXPECT_EQ(pipe.backendStatus().divergences, 0);
  std::printf("real V1_01 static: %d poses, max drift from the first pose %.4f m\n", poses, max_drift_m);
}

}  // namespace
}  // namespace lmsckf::pipeline

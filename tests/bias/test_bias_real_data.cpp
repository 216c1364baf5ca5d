// The targets on real EuRoC IMU data. Bundled: the first 3 s of
// V1_01 (tests/data/euroc_v101_excerpt). Shared (skipped when absent): the
// full 145 s V1_01 stream and the 40 s V1_02 excerpt with ground truth.
#include <gtest/gtest.h>

#include <filesystem>

#include "bias/bias_evaluation.h"
#include "bias/gyro_bias_corrector.h"
#include "common/test_paths.h"
#include "dataset/euroc_dataset.h"
#include "dataset/ground_truth.h"

using namespace lmsckf;
using namespace lmsckf::bias;

namespace {
// EuRoC V1_01 ground-truth gyro bias at the first image (V1_01_easy.csv).
const Eigen::Vector3d kV101Bias(-0.00224703, 0.0215352, 0.0770299);

std::vector<BiasTrackPoint> runCsv(const std::string& csv, const GyroBiasConfig& cfg = GyroBiasConfig{}) {
  GyroBiasCorrector c(cfg);
  ImuCsvReader reader(csv);
  ImuSample s;
  std::vector<BiasTrackPoint> track;
  while (reader.next(s)) {
    c.addImu(s);
    const auto& e = c.estimate();
    track.push_back({s.t_ns, e.bias_radps, e.covariance_radps2.diagonal().cwiseSqrt()});
  }
  return track;
}
}  // namespace

TEST(BiasRealData, BundledV101ExcerptConvergesWithin3Seconds) {
  const std::string csv = test::testDataDir() + "/euroc_v101_excerpt/mav0/imu0/data.csv";
  if (!std::filesystem::exists(csv)) GTEST_SKIP() << "bundled excerpt missing: " << csv;
  const auto track = runCsv(csv);
  ASSERT_GT(track.size(), 550u);
  const Eigen::Vector3d err = track.back().bias_radps - kV101Bias;
  EXPECT_LT(err.cwiseAbs().maxCoeff(), 1.5e-3) << err.transpose();
}

TEST(BiasRealData, V101MicroWithin1p5e3After3sAndNoDivergenceInFlight) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const std::string csv = shared + "/euroc_v101_micro/mav0/imu0/data.csv";
  const GroundTruth gt = loadGroundTruth(shared + "/euroc_groundtruth/V1_01_easy.csv");
  ASSERT_TRUE(gt.has_velocity_and_biases);
  const auto track = runCsv(csv);
  const int64_t t0 = track.front().t_ns;
  int checked = 0;
  for (const auto& p : track) {
    const double t = toSeconds(p.t_ns - t0);
    if (t < 3.0 || t > 4.5) continue;  // the MAV is still on the floor until ~4.7 s
    Eigen::Vector3d g;
    ASSERT_TRUE(groundTruthBiasAt(gt, p.t_ns, &g));
    ASSERT_LT((p.bias_radps - g).cwiseAbs().maxCoeff(), 1.5e-3)
        << "t=" << t << " err " << (p.bias_radps - g).transpose();
    ++checked;
  }
  EXPECT_GT(checked, 250);
  const BiasEvaluation ev = evaluateBiasTrack(track, gt, 3.0, 2e-3);
  EXPECT_GT(ev.compared, 28000u);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(ev.rmse_after_t(a), 3e-3) << "axis " << a;
    EXPECT_LT(ev.max_abs_after_t(a), 5e-3) << "axis " << a;  // no divergence in flight
  }
}

TEST(BiasRealData, V102ExcerptRmseBelow3e3) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const std::string dir = shared + "/euroc_v102_imu_gt_excerpt/mav0";
  const GroundTruth gt = loadGroundTruth(dir + "/gt0/data.csv");
  const auto track = runCsv(dir + "/imu0/data.csv");
  const BiasEvaluation ev = evaluateBiasTrack(track, gt, 3.0, 2e-3);
  EXPECT_GT(ev.compared, 7000u);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(ev.rmse_after_t(a), 3e-3) << "axis " << a;
    EXPECT_LT(ev.max_abs_after_t(a), 5e-3) << "axis " << a;
  }
}

// Bad input is rejected with a message; divergence triggers an online reset.
#include <gtest/gtest.h>

#include <limits>

#include "dataset/calibration.h"
#include "msckf/estimator.h"
#include "sim.h"

namespace lmsckf::msckf {
namespace {

TEST(MsckfHealth, RejectsNanAndTimeGoingBackwards) {
  test::SimConfig sc;
  sc.duration_s = 3.0;
  sc.still_s = 3.0;
  sc.landmarks = 300;
  const test::Simulator sim(sc, eurocDefaultCalibration());
  Estimator est(eurocDefaultCalibration(), MsckfConfig());
  size_t k = 0;
  int outputs = 0;
  for (size_t i = 0; i < sim.frames.size(); ++i) {
    while (k < sim.imu.size() && sim.imu[k].t_ns <= sim.frames[i].t_ns) {
      est.addImu(sim.imu[k]);
      if (k % 50 == 7) {
        ImuSample bad = sim.imu[k];
        bad.t_ns += 1;
        bad.acc_mps2.x() = std::numeric_limits<double>::quiet_NaN();
        est.addImu(bad);             // NaN
        est.addImu(sim.imu[k - 3]);  // back in time
      }
      ++k;
    }
    FeatureFrame fr = sim.frames[i];
    if (!fr.features.empty()) fr.features[0].xy0_norm.y() = std::numeric_limits<double>::infinity();
    if (est.addFeatures(fr)) ++outputs;
    if (i > 0) {
      EXPECT_FALSE(est.addFeatures(sim.frames[i - 1]));  // an old frame
    }
  }
  const EstimatorStatus s = est.status();
  EXPECT_TRUE(s.initialized);
  EXPECT_GT(outputs, 30);
  EXPECT_GT(s.rejected_inputs, 100u);
  EXPECT_FALSE(s.last_error.empty());
  // Still the whole time: the estimate stays put.
  EXPECT_LT(est.filterState().imu.p_G_I.norm(), 0.02);
  EXPECT_EQ(s.divergences, 0);
}

TEST(MsckfHealth, DivergenceIsDetectedAndResetOnline) {
  test::SimConfig sc;
  sc.duration_s = 8.0;
  sc.still_s = 1.5;
  const test::Simulator sim(sc, eurocDefaultCalibration());
  Estimator est(eurocDefaultCalibration(), MsckfConfig());
  size_t k = 0;
  int after_reset_outputs = 0;
  for (size_t i = 0; i < sim.frames.size(); ++i) {
    while (k < sim.imu.size() && sim.imu[k].t_ns <= sim.frames[i].t_ns) {
      ImuSample s = sim.imu[k++];
      // A burst of absurd (but finite) accelerations at 4 s: the velocity explodes.
      if (s.t_ns > sim.imu.front().t_ns + toNanoseconds(4.0) && s.t_ns < sim.imu.front().t_ns + toNanoseconds(4.3))
        s.acc_mps2 += Eigen::Vector3d(300.0, 200.0, -250.0);
      est.addImu(s);
    }
    const auto odo = est.addFeatures(sim.frames[i]);
    if (odo && est.status().resets > 0) {
      ++after_reset_outputs;
      EXPECT_TRUE(odo->p_W_B.allFinite());
    }
  }
  const EstimatorStatus s = est.status();
  std::printf("divergences %d, resets %d, last: %s\n", s.divergences, s.resets, s.last_divergence.c_str());
  EXPECT_GE(s.divergences, 1);
  EXPECT_GE(s.resets, 1);
  EXPECT_FALSE(s.last_divergence.empty());
  EXPECT_TRUE(s.initialized);
  EXPECT_GT(after_reset_outputs, 10);
}

TEST(MsckfHealth, ImuRatePoseFollowsTheImu) {
  test::SimConfig sc;
  sc.duration_s = 5.0;
  sc.still_s = 1.2;
  const test::Simulator sim(sc, eurocDefaultCalibration());
  Estimator est(eurocDefaultCalibration(), MsckfConfig());
  EXPECT_FALSE(est.imuRatePose());
  test::run(sim, est, [](size_t, const OdometryEstimate*) {});
  // Feed 5 more IMU samples (25 ms): the IMU-rate pose moves ahead of the last frame.
  const int64_t t_frame = sim.frames.back().t_ns;
  int fed = 0;
  for (const ImuSample& s : sim.imu)
    if (s.t_ns > t_frame && fed < 5) {
      est.addImu(s);
      ++fed;
    }
  const auto p = est.imuRatePose();
  ASSERT_TRUE(p);
  EXPECT_GT(p->t_ns, t_frame);
  EXPECT_TRUE(p->p_W_B.allFinite());
  EXPECT_LT((p->p_W_B - est.filterState().imu.p_G_I).norm(), 0.1);
  EXPECT_GT(p->pose_covariance(0, 0), 0.0);
}

}  // namespace
}  // namespace lmsckf::msckf

// End-to-end filter tests on the simulated stereo features: accuracy,
// consistency (NEES), outlier rejection.
#include <gtest/gtest.h>

#include <cmath>

#include "common/math.h"
#include "dataset/calibration.h"
#include "msckf/estimator.h"
#include "sim.h"

namespace lmsckf::msckf {
namespace {

struct RunResult {
  double max_pos_err_m = 0.0;
  double final_pos_err_m = 0.0;
  double rmse_pos_m = 0.0;
  double max_att_err_rad = 0.0;
  double mean_nees = 0.0;  ///< 6-dof pose NEES (attitude + position)
  double mean_nees_vel = 0.0;
  int frames = 0;
  EstimatorStatus status;
};

ImuState truthState(const test::Truth& x, int64_t t_ns) {
  ImuState s;
  s.t_ns = t_ns;
  s.q_I_G = JplQuaternion::fromRotationMatrix(x.R_G_I.transpose());
  s.p_G_I = x.p_G_I;
  s.v_G_I = x.v_G_I;
  return s;
}

// Starts the filter at the true state of frame 0 and runs all frames.
RunResult runFromTruth(const test::Simulator& sim, const MsckfConfig& cfg) {
  Estimator est(eurocDefaultCalibration(), cfg);
  RunResult res;
  size_t k = 0;
  while (k < sim.imu.size() && sim.imu[k].t_ns <= sim.frames[0].t_ns) est.addImu(sim.imu[k++]);
  est.initializeAt(truthState(sim.frame_truth[0], sim.frames[0].t_ns));
  double se = 0.0, nees = 0.0, nees_v = 0.0;
  for (size_t i = 0; i < sim.frames.size(); ++i) {
    while (k < sim.imu.size() && sim.imu[k].t_ns <= sim.frames[i].t_ns) est.addImu(sim.imu[k++]);
    const auto odo = est.addFeatures(sim.frames[i]);
    if (!odo) continue;
    const test::Truth& x = sim.frame_truth[i];
    const FilterState& f = est.filterState();
    const Eigen::Vector3d dp = x.p_G_I - f.imu.p_G_I;
    const Eigen::Vector3d dth = -logSO3(x.R_G_I.transpose() * f.imu.R_I_G().transpose());
    const Eigen::Vector3d dv = x.v_G_I - f.imu.v_G_I;
    Eigen::Matrix<double, 6, 1> e;
    e << dth, dp;
    Eigen::Matrix<double, 6, 6> P;
    P << f.P.block<3, 3>(kTheta, kTheta), f.P.block<3, 3>(kTheta, kPos), f.P.block<3, 3>(kPos, kTheta),
        f.P.block<3, 3>(kPos, kPos);
    nees += e.dot(P.ldlt().solve(e));
    nees_v += dv.dot(f.P.block<3, 3>(kVel, kVel).ldlt().solve(dv));
    se += dp.squaredNorm();
    res.max_pos_err_m = std::max(res.max_pos_err_m, dp.norm());
    res.max_att_err_rad = std::max(res.max_att_err_rad, dth.norm());
    res.final_pos_err_m = dp.norm();
    ++res.frames;
  }
  res.rmse_pos_m = std::sqrt(se / std::max(res.frames, 1));
  res.mean_nees = nees / std::max(res.frames, 1);
  res.mean_nees_vel = nees_v / std::max(res.frames, 1);
  res.status = est.status();
  return res;
}

void print(const char* name, const RunResult& r) {
  std::printf(
      "%s: frames %d, pos RMSE %.4f m, max %.4f m, final %.4f m, max att %.4f rad, NEES(6) %.2f, NEES_v(3) %.2f, "
      "used %llu, chi2 rejects %llu, window %d, mean %.2f ms, divergences %d\n",
      name, r.frames, r.rmse_pos_m, r.max_pos_err_m, r.final_pos_err_m, r.max_att_err_rad, r.mean_nees, r.mean_nees_vel,
      static_cast<unsigned long long>(r.status.total_features_used),
      static_cast<unsigned long long>(r.status.total_chi2_rejects), r.status.window_size, r.status.mean_frame_ms,
      r.status.divergences);
}

TEST(MsckfFilter, TracksSimulatedStereoAccuratelyAndConsistently) {
  // 0.5 px pixel noise, and the filter told so (the 1 px case is in docs/msckf.md).
  test::SimConfig sc;
  sc.duration_s = 20.0;
  sc.pixel_noise_px = 0.5;
  const test::Simulator sim(sc, eurocDefaultCalibration());
  MsckfConfig cfg;
  cfg.pixel_noise_px = 0.5;
  const RunResult r = runFromTruth(sim, cfg);
  print("oc", r);
  EXPECT_EQ(r.status.divergences, 0);
  EXPECT_GT(r.frames, 380);
  EXPECT_LT(r.max_pos_err_m, 0.05);  // < 5 cm over 20 s
  EXPECT_LT(r.max_att_err_rad, 0.01);
  // Consistency: the pose NEES should be ~6 (dof); allow a factor ~2 either way.
  EXPECT_GT(r.mean_nees, 1.5);
  EXPECT_LT(r.mean_nees, 14.0);
  EXPECT_LT(r.mean_nees_vel, 8.0);
}

double rejectRatio(const EstimatorStatus& s) {
  const double bad = static_cast<double>(s.total_chi2_rejects + s.total_triangulation_failures);
  return bad / (bad + static_cast<double>(s.total_features_used));
}

TEST(MsckfFilter, RejectsInjectedOutliers) {
  test::SimConfig sc;
  sc.duration_s = 10.0;
  sc.outlier_fraction = 0.03;  // 3 % of the observations moved by 20 px
  const test::Simulator sim(sc, eurocDefaultCalibration());
  const RunResult bad = runFromTruth(sim, MsckfConfig());
  sc.outlier_fraction = 0.0;
  const RunResult clean = runFromTruth(test::Simulator(sc, eurocDefaultCalibration()), MsckfConfig());
  print("outliers", bad);
  print("clean", clean);
  std::printf("rejected (chi2 + triangulation): clean %.3f, with outliers %.3f\n", rejectRatio(clean.status),
              rejectRatio(bad.status));
  EXPECT_EQ(bad.status.divergences, 0);
  // Clean: the 95 % gate rejects about 5 % of good tracks, as it should.
  const double clean_chi2 = static_cast<double>(clean.status.total_chi2_rejects) /
                            static_cast<double>(clean.status.total_chi2_rejects + clean.status.total_features_used);
  EXPECT_GT(clean_chi2, 0.02);
  EXPECT_LT(clean_chi2, 0.09);
  EXPECT_GT(rejectRatio(bad.status), rejectRatio(clean.status) + 0.05);
  EXPECT_LT(bad.max_pos_err_m, 0.06);
}

}  // namespace
}  // namespace lmsckf::msckf

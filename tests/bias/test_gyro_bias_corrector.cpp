// Behaviour of the corrector on synthetic IMU streams: convergence, the
// unobservable direction, gating, gaps, out-of-order and non-finite input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "bias/gyro_bias_corrector.h"
#include "bias/synthetic_imu.h"

using namespace lmsckf;
using namespace lmsckf::bias;
using lmsckf::test::makeSyntheticImu;
using lmsckf::test::SyntheticImuSpec;

namespace {
// EuRoC-like mounting: IMU x axis nearly up.
Eigen::Vector4d eurocLikeAttitude() {
  return tiltFromAccelerometer(Eigen::Vector3d(9.07, 0.12, -3.69));
}

GyroBiasCorrector run(const GyroBiasConfig& cfg, const std::vector<ImuSample>& imu) {
  GyroBiasCorrector c(cfg);
  for (const auto& s : imu) c.addImu(s);
  return c;
}
}  // namespace

TEST(GyroBiasCorrector, StaticStreamConvergesOnAllAxesInBothModes) {
  SyntheticImuSpec spec;
  spec.duration_s = 5.0;
  spec.q0_I_G = eurocLikeAttitude();
  const auto imu = makeSyntheticImu(spec);
  for (FilterMode mode : {FilterMode::kErrorState, FilterMode::kPaper}) {
    GyroBiasConfig cfg;
    cfg.mode = mode;
    const GyroBiasCorrector c = run(cfg, imu);
    const Eigen::Vector3d err = c.estimate().bias_radps - spec.bias_radps;
    // static_min_bias_sigma_radps (5e-4) caps the zero-rate information.
    EXPECT_LT(err.cwiseAbs().maxCoeff(), 1e-3) << toString(mode) << " err " << err.transpose();
    EXPECT_TRUE(c.estimate().valid);
    EXPECT_GT(c.counters().staticDutyCycle(), 0.8);
    EXPECT_GT(c.counters().gateDutyCycle(), 0.9);
    const auto obs = c.observability();
    for (int i = 0; i < 3; ++i) EXPECT_EQ(obs.axis[i], AxisStatus::kConverged) << i;
  }
}

TEST(GyroBiasCorrector, WithoutZeroRateUpdatesTheGravityAxisStaysUnobservable) {
  // Level, still IMU, only the gravity update: the bias along gravity (z
  // here) must neither converge nor drift; x and y converge.
  SyntheticImuSpec spec;
  spec.duration_s = 30.0;
  spec.bias_radps = Eigen::Vector3d(0.01, -0.02, 0.03);
  const auto imu = makeSyntheticImu(spec);
  GyroBiasConfig cfg;
  cfg.static_update = false;
  cfg.acc_sigma_min_mps2 = 0.05;
  const GyroBiasCorrector c = run(cfg, imu);
  const Eigen::Vector3d b = c.estimate().bias_radps;
  EXPECT_NEAR(b.x(), 0.01, 1e-3);
  EXPECT_NEAR(b.y(), -0.02, 1e-3);
  // Stays at its prior (0), not pulled towards 0.03: no spurious information. How far it wanders is set by the
  // noise realization (this seed: -6e-5; 20 realizations, seeds 1-10 each drawn in two orders: |b_z| <= 9e-4); a
  // filter that gained information along gravity would move towards 0.03.
  EXPECT_NEAR(b.z(), 0.0, 1.5e-3);
  const auto obs = c.observability();
  EXPECT_NEAR(obs.gravity_dir_I.z(), 1.0, 1e-3);
  EXPECT_NEAR(obs.sigma_along_gravity_radps, cfg.initial_bias_sigma_radps, 1e-3);  // prior kept
  EXPECT_LT(obs.sigma_max_horizontal_radps, 1e-3);
  EXPECT_EQ(obs.axis[2], AxisStatus::kUnobservable);
  EXPECT_EQ(obs.axis[0], AxisStatus::kConverged);
  EXPECT_FALSE(c.estimate().valid);  // one axis unknown: not valid
}

TEST(GyroBiasCorrector, RotatingTheGravityAxisMakesEveryComponentObservable) {
  // Slow tumbling about a horizontal axis moves gravity through the IMU
  // frame: all three bias components become observable from gravity alone.
  SyntheticImuSpec spec;
  spec.duration_s = 60.0;
  spec.bias_radps = Eigen::Vector3d(0.01, -0.02, 0.03);
  spec.rate_I = [](double t) { return Eigen::Vector3d(0.3 * std::sin(0.2 * t), 0.25 * std::cos(0.13 * t), 0.1); };
  const auto imu = makeSyntheticImu(spec);
  GyroBiasConfig cfg;
  cfg.static_update = false;
  cfg.acc_sigma_min_mps2 = 0.05;
  const GyroBiasCorrector c = run(cfg, imu);
  const Eigen::Vector3d err = c.estimate().bias_radps - spec.bias_radps;
  EXPECT_LT(err.cwiseAbs().maxCoeff(), 1e-3) << err.transpose();
  EXPECT_EQ(c.counters().static_updates, 0u);
}

TEST(GyroBiasCorrector, SteadyTurnAboutGravityIsNotMistakenForRest) {
  // A constant yaw rate: small gyro scatter, fixed gravity direction. The
  // zero-rate detector must not take 0.3 rad/s for bias.
  SyntheticImuSpec spec;
  spec.duration_s = 10.0;
  const auto still = makeSyntheticImu(spec);
  SyntheticImuSpec turn = spec;
  turn.rate_I = [](double) { return Eigen::Vector3d(0, 0, 0.3); };
  turn.seed = 9;
  auto turning = makeSyntheticImu(turn);
  for (auto& s : turning) s.t_ns += still.back().t_ns + 5'000'000 - turning.front().t_ns;
  GyroBiasCorrector c;
  for (const auto& s : still) c.addImu(s);
  const uint64_t static_before = c.counters().static_updates;
  for (const auto& s : turning) c.addImu(s);
  EXPECT_LT(c.counters().static_updates - static_before, 20u);
  EXPECT_LT((c.estimate().bias_radps - spec.bias_radps).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(GyroBiasCorrector, SlowTurnAboutAHorizontalAxisEndsTheRestPhase) {
  // 0.012 rad/s about a horizontal axis: each 0.5 s window looks still (tilt
  // change between its halves 3 mrad < 4 mrad), but the gravity direction
  // drifts against the rest phase's anchor, so the zero-rate update stops.
  SyntheticImuSpec spec;
  spec.duration_s = 10.0;
  spec.rate_I = [](double) { return Eigen::Vector3d(0.012, 0, 0); };
  const auto imu = makeSyntheticImu(spec);
  GyroBiasCorrector c;
  for (const auto& s : imu) c.addImu(s);
  EXPECT_LT(c.counters().static_updates, 200u);  // at most ~1 s of 9.5 s
}

TEST(GyroBiasCorrector, GateRejectsLargeSpecificForceAndFastRotation) {
  SyntheticImuSpec spec;
  spec.duration_s = 4.0;
  spec.lin_acc_I = [](double t) { return Eigen::Vector3d(0, 0, t > 2.0 ? 3.0 : 0.0); };  // |a| = g + 3
  const auto imu = makeSyntheticImu(spec);
  GyroBiasCorrector c;
  for (const auto& s : imu) c.addImu(s);
  // ~2 s of 4 s fail the norm test (plus the moving-average/jerk transition).
  EXPECT_NEAR(c.counters().gateDutyCycle(), 0.5, 0.05);
  EXPECT_GT(c.counters().gate_rejected_norm, 350u);

  SyntheticImuSpec fast;
  fast.duration_s = 2.0;
  fast.rate_I = [](double) { return Eigen::Vector3d(1.0, 0.0, 0.0); };
  GyroBiasCorrector c2;
  for (const auto& s : makeSyntheticImu(fast)) c2.addImu(s);
  EXPECT_LT(c2.counters().gateDutyCycle(), 0.05);
  EXPECT_GT(c2.counters().gate_rejected_rate, 350u);
}

TEST(GyroBiasCorrector, GapsAreCountedAndNotIntegrated) {
  SyntheticImuSpec spec;
  spec.duration_s = 6.0;
  spec.q0_I_G = eurocLikeAttitude();
  auto imu = makeSyntheticImu(spec);
  for (std::size_t i = 600; i < imu.size(); ++i) imu[i].t_ns += 2'000'000'000LL;  // 2 s hole after 3 s
  GyroBiasCorrector c;
  int gaps = 0;
  for (const auto& s : imu) gaps += (c.addImu(s) == SampleResult::kGap);
  EXPECT_EQ(gaps, 1);
  EXPECT_EQ(c.counters().gaps, 1u);
  EXPECT_NE(c.lastWarning().find("gap"), std::string::npos);
  EXPECT_LT((c.estimate().bias_radps - spec.bias_radps).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(GyroBiasCorrector, OutOfOrderAndNonFiniteSamplesAreDroppedAndCounted) {
  SyntheticImuSpec spec;
  spec.duration_s = 4.0;
  const auto imu = makeSyntheticImu(spec);
  GyroBiasCorrector c;
  int n = 0;
  for (const auto& s : imu) {
    c.addImu(s);
    if (++n == 300) {
      ImuSample old = imu[100];
      EXPECT_EQ(c.addImu(old), SampleResult::kDroppedOutOfOrder);
      EXPECT_NE(c.lastWarning().find("not after"), std::string::npos);
      ImuSample dup = s;
      EXPECT_EQ(c.addImu(dup), SampleResult::kDroppedOutOfOrder);  // same stamp
      ImuSample bad = s;
      bad.t_ns += 1;
      bad.gyro_radps.x() = std::nan("");
      EXPECT_EQ(c.addImu(bad), SampleResult::kDroppedNonFinite);
      bad.gyro_radps.x() = 0;
      bad.acc_mps2.z() = INFINITY;
      EXPECT_EQ(c.addImu(bad), SampleResult::kDroppedNonFinite);
      EXPECT_NE(c.lastWarning().find("non-finite"), std::string::npos);
    }
  }
  EXPECT_EQ(c.counters().dropped_out_of_order, 2u);
  EXPECT_EQ(c.counters().dropped_non_finite, 2u);
  EXPECT_EQ(c.counters().samples_in, imu.size() + 4);
  EXPECT_TRUE(c.estimate().bias_radps.allFinite());
  EXPECT_LT((c.estimate().bias_radps - spec.bias_radps).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(GyroBiasCorrector, CompensateRemovesTheEstimatedBias) {
  SyntheticImuSpec spec;
  spec.duration_s = 3.0;
  const auto imu = makeSyntheticImu(spec);
  GyroBiasCorrector c;
  for (const auto& s : imu) c.addImu(s);
  const ImuSample out = c.compensate(imu.back());
  EXPECT_EQ(out.t_ns, imu.back().t_ns);
  EXPECT_EQ(out.acc_mps2, imu.back().acc_mps2);
  EXPECT_LT((out.gyro_radps - (imu.back().gyro_radps - c.estimate().bias_radps)).norm(), 1e-15);
  EXPECT_EQ(c.estimate().t_ns, imu.back().t_ns);
}

TEST(GyroBiasCorrector, CovarianceStaysSymmetricPositiveInBothModes) {
  SyntheticImuSpec spec;
  spec.duration_s = 20.0;
  spec.q0_I_G = eurocLikeAttitude();
  spec.rate_I = [](double t) { return Eigen::Vector3d(0.4 * std::sin(t), 0.2 * std::cos(0.7 * t), 0.1); };
  spec.lin_acc_I = [](double t) { return Eigen::Vector3d(0.5 * std::sin(2 * t), 0.3 * std::cos(t), 0.0); };
  const auto imu = makeSyntheticImu(spec);
  for (FilterMode mode : {FilterMode::kErrorState, FilterMode::kPaper}) {
    GyroBiasConfig cfg;
    cfg.mode = mode;
    const GyroBiasCorrector c = run(cfg, imu);
    const Eigen::Matrix3d P = c.biasCovariance();
    EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(P);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << toString(mode);
    EXPECT_TRUE(c.estimate().bias_radps.allFinite());
  }
}

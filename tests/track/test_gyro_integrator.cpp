#include <gtest/gtest.h>

#include "common/error.h"
#include "common/math.h"
#include "track/gyro_integrator.h"

using lmsckf::ImuSample;
using lmsckf::track::GyroIntegrator;

namespace {
constexpr int64_t kMs = 1'000'000;
void feed(GyroIntegrator& g, int64_t t0, int64_t t1, int64_t dt, const Eigen::Vector3d& w) {
  for (int64_t t = t0; t <= t1; t += dt) {
    ImuSample s;
    s.t_ns = t;
    s.gyro_radps = w;
    g.add(s);
  }
}
}  // namespace

TEST(GyroIntegrator, ConstantRateGivesExpOfRateTimesInterval) {
  GyroIntegrator g(1000, 0.025);
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  feed(g, 0, 200 * kMs, 5 * kMs, w);
  // Frame stamps between IMU samples on purpose.
  const auto R = g.integrate(12 * kMs, 62 * kMs);
  ASSERT_TRUE(R.has_value());
  const Eigen::Matrix3d expected = lmsckf::expSO3(w * 0.05);
  EXPECT_LT((lmsckf::logSO3(expected.transpose() * *R)).norm(), 1e-9);
}

TEST(GyroIntegrator, LinearlyChangingRateIsIntegratedAccurately) {
  GyroIntegrator g(1000, 0.025);
  // w(t) = a t about z: angle = a/2 (t1^2 - t0^2).
  const double a = 4.0;
  for (int64_t t = 0; t <= 300 * kMs; t += 5 * kMs) {
    ImuSample s;
    s.t_ns = t;
    s.gyro_radps = Eigen::Vector3d(0, 0, a * t * 1e-9);
    g.add(s);
  }
  const auto R = g.integrate(100 * kMs, 150 * kMs);
  ASSERT_TRUE(R.has_value());
  const double angle = lmsckf::logSO3(*R).z();
  EXPECT_NEAR(angle, 0.5 * a * (0.15 * 0.15 - 0.1 * 0.1), 1e-9);
}

TEST(GyroIntegrator, BiasIsSubtracted) {
  GyroIntegrator g(1000, 0.025);
  const Eigen::Vector3d b(0.01, 0.02, 0.08);
  feed(g, 0, 100 * kMs, 5 * kMs, b);
  g.setBias(b);
  const auto R = g.integrate(10 * kMs, 60 * kMs);
  ASSERT_TRUE(R.has_value());
  EXPECT_LT((*R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(GyroIntegrator, GapOrMissingCoverageGivesNoPrior) {
  GyroIntegrator g(1000, 0.025);
  feed(g, 0, 40 * kMs, 5 * kMs, Eigen::Vector3d::Zero());
  feed(g, 100 * kMs, 200 * kMs, 5 * kMs, Eigen::Vector3d::Zero());  // 60 ms hole
  EXPECT_FALSE(g.integrate(20 * kMs, 120 * kMs).has_value());
  EXPECT_TRUE(g.integrate(120 * kMs, 170 * kMs).has_value());
  EXPECT_FALSE(g.integrate(180 * kMs, 400 * kMs).has_value());  // IMU stops before the frame
  EXPECT_FALSE(g.integrate(170 * kMs, 120 * kMs).has_value());  // reversed
  GyroIntegrator empty(10, 0.025);
  EXPECT_FALSE(empty.integrate(0, 50 * kMs).has_value());
}

TEST(GyroIntegrator, DropsOutOfOrderAndRejectsNonFinite) {
  GyroIntegrator g(1000, 0.025);
  feed(g, 0, 50 * kMs, 5 * kMs, Eigen::Vector3d::Zero());
  ImuSample late;
  late.t_ns = 20 * kMs;
  g.add(late);
  EXPECT_EQ(g.droppedSamples(), 1u);
  ImuSample bad;
  bad.t_ns = 60 * kMs;
  bad.gyro_radps.x() = std::nan("");
  EXPECT_THROW(g.add(bad), lmsckf::InputError);
}

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "common/math.h"
#include "synth/random.h"
#include "track/landmark_check.h"

using lmsckf::expSO3;
using lmsckf::track::LandmarkCheck;
using lmsckf::track::LandmarkCheckOptions;
using lmsckf::track::LandmarkCheckResult;
using lmsckf::track::LandmarkObservation;

namespace {

constexpr double kF = 458.0;  // EuRoC-like focal length (px)

/// A EuRoC-like stereo rig (11 cm baseline, cam1 to the right) flying past a
/// cloud of static points 1.5-6 m ahead, observed with pixel noise.
struct Flight {
  Eigen::Matrix3d R_C1_C0 = expSO3(Eigen::Vector3d(0.002, -0.003, 0.001));
  Eigen::Vector3d t_C1_C0 = Eigen::Vector3d(-0.11, 0.0005, 0.0008);
  std::vector<Eigen::Vector3d> points_W;
  std::mt19937 rng{7u};
  double noise_px = 0.2;

  explicit Flight(int n) {
    std::uniform_real_distribution<double> u(-0.5, 0.5), uz(1.5, 6.0);
    for (int i = 0; i < n; ++i) {
      const double z = uz(rng);
      const double y = u(rng) * 0.7 * z;  // y before x: see synth::drawVector3
      points_W.emplace_back(u(rng) * z, y, z);
    }
  }
  /// Camera k: moves sideways and forward (5 cm/frame) while turning.
  Eigen::Matrix3d R_W_C(int k) const { return expSO3(Eigen::Vector3d(0.004 * k, 0.006 * k, -0.002 * k)); }
  Eigen::Vector3d p_W_C(int k) const { return Eigen::Vector3d(0.05 * k, 0.01 * k, 0.02 * k); }
  /// R_Ccur_Cprev from the true poses (the gyro prior).
  Eigen::Matrix3d gyro(int k) const { return R_W_C(k).transpose() * R_W_C(k - 1); }

  LandmarkObservation observe(uint64_t id, const Eigen::Vector3d& p_W, int k) {
    std::normal_distribution<double> n(0.0, noise_px / kF);
    const Eigen::Vector3d p_C = R_W_C(k).transpose() * (p_W - p_W_C(k));
    const Eigen::Vector3d q = R_C1_C0 * p_C + t_C1_C0;
    LandmarkObservation o;
    o.id = id;
    const auto draw = [&] { return n(rng); };
    o.xy0 = p_C.head<2>() / p_C.z() + lmsckf::synth::drawVector2(draw);
    o.has_cam1 = true;
    o.xy1 = q.head<2>() / q.z() + lmsckf::synth::drawVector2(draw);
    o.depth_m = p_C.z();  // the tracker's stereo depth (its noise enters through xy0/xy1)
    return o;
  }
  std::vector<LandmarkObservation> frame(int k) {
    std::vector<LandmarkObservation> obs;
    for (size_t i = 0; i < points_W.size(); ++i) obs.push_back(observe(i + 1, points_W[i], k));
    return obs;
  }
};

LandmarkCheck makeCheck(const Flight& f) {
  return LandmarkCheck(f.R_C1_C0, f.t_C1_C0, kF, kF, LandmarkCheckOptions{});
}

}  // namespace

TEST(LandmarkCheck, ConsistentTracksPassAndThePoseIsAccurate) {
  Flight f(80);
  LandmarkCheck check = makeCheck(f);
  const LandmarkCheckResult first = check.process(Eigen::Matrix3d::Identity(), false, f.frame(0));
  EXPECT_FALSE(first.pose_trusted);  // nothing to compare with yet
  EXPECT_EQ(check.landmarks(), 80u);
  int rejected = 0;
  for (int k = 1; k <= 30; ++k) {
    const LandmarkCheckResult r = check.process(f.gyro(k), true, f.frame(k));
    ASSERT_TRUE(r.pose_trusted) << "frame " << k;
    EXPECT_EQ(r.landmarks_used, 80);
    EXPECT_LT(r.median_residual_px, 0.4) << "frame " << k;
    for (const auto& v : r.verdicts) {
      EXPECT_TRUE(v.checked);
      rejected += !v.cam0_consistent + !v.cam1_consistent;
    }
  }
  // 30 frames x 80 tracks x 2 cameras with 0.2 px noise: gates of 1 px (cam0) and 1.5 px
  // (cam1, one axis) are 5 and 7.5 sigma.
  EXPECT_LE(rejected, 2);
}

TEST(LandmarkCheck, WorksWithoutTheGyroPrior) {
  Flight f(60);
  LandmarkCheck check = makeCheck(f);
  check.process(Eigen::Matrix3d::Identity(), false, f.frame(0));
  for (int k = 1; k <= 10; ++k) {
    const LandmarkCheckResult r = check.process(Eigen::Matrix3d::Identity(), false, f.frame(k));
    ASSERT_TRUE(r.pose_trusted) << "frame " << k;
    EXPECT_LT(r.median_residual_px, 0.4);
  }
}

TEST(LandmarkCheck, DropsAWrongCam1MatchKeepsTheTrack) {
  Flight f(60);
  LandmarkCheck check = makeCheck(f);
  for (int k = 0; k <= 12; ++k) {
    std::vector<LandmarkObservation> obs = f.frame(k);
    if (k == 12) obs[5].xy1.x() += 3.0 / kF;  // a look-alike 3 px along the epipolar line
    const LandmarkCheckResult r = check.process(k ? f.gyro(k) : Eigen::Matrix3d::Identity(), k > 0, obs);
    if (k < 12) continue;
    EXPECT_TRUE(r.verdicts[5].cam0_consistent);
    EXPECT_FALSE(r.verdicts[5].cam1_consistent);
    EXPECT_NEAR(r.verdicts[5].residual_cam1_px, 3.0, 0.8);
    EXPECT_GT(r.verdicts[5].predicted_depth_m, 1.0);
    EXPECT_TRUE(r.verdicts[6].cam1_consistent);
  }
  EXPECT_EQ(check.landmarks(), 60u);  // the landmark stays, unfused with the bad match
}

TEST(LandmarkCheck, CatchesAnOcclusionCornerThatSlidesALittleEachFrame) {
  // A T-junction: where a foreground edge crosses the background, the "corner"
  // is a different 3D point in every view. Modelled as a point that moves 2 cm
  // per frame along the background: every two-frame test sees a small step.
  Flight f(60);
  LandmarkCheck check = makeCheck(f);
  const Eigen::Vector3d start_W = f.points_W[0] + Eigen::Vector3d(0.0, 0.0, 0.5);
  int caught_at = -1;
  for (int k = 0; k <= 20 && caught_at < 0; ++k) {
    std::vector<LandmarkObservation> obs = f.frame(k);
    obs.push_back(f.observe(1000, start_W + Eigen::Vector3d(0.02 * k, 0.0, 0.0), k));
    const LandmarkCheckResult r = check.process(k ? f.gyro(k) : Eigen::Matrix3d::Identity(), k > 0, obs);
    if (!r.verdicts.back().cam0_consistent || !r.verdicts.back().cam1_consistent) caught_at = k;
    for (size_t i = 0; i + 1 < r.verdicts.size(); ++i)
      EXPECT_TRUE(r.verdicts[i].cam0_consistent && r.verdicts[i].cam1_consistent) << "frame " << k << " track " << i;
  }
  ASSERT_GT(caught_at, 0);
  EXPECT_LE(caught_at, 8);
}

TEST(LandmarkCheck, TooFewLandmarksMeansNoTestAndAFreshMap) {
  Flight f(8);  // below min_landmarks (12)
  LandmarkCheck check = makeCheck(f);
  for (int k = 0; k <= 5; ++k) {
    std::vector<LandmarkObservation> obs = f.frame(k);
    obs[0].xy1.x() += 10.0 / kF;
    const LandmarkCheckResult r = check.process(k ? f.gyro(k) : Eigen::Matrix3d::Identity(), k > 0, obs);
    EXPECT_FALSE(r.pose_trusted);
    for (const auto& v : r.verdicts) EXPECT_TRUE(!v.checked && v.cam0_consistent && v.cam1_consistent);
  }
}

TEST(LandmarkCheck, AFrameThatDisagreesWithTheMapRestartsIt) {
  // After a tracking failure every track is wrong: the check must not reject
  // them all as outliers but start again from the current frame.
  Flight f(40);
  LandmarkCheck check = makeCheck(f);
  for (int k = 0; k <= 3; ++k) check.process(k ? f.gyro(k) : Eigen::Matrix3d::Identity(), k > 0, f.frame(k));
  std::vector<LandmarkObservation> scrambled = f.frame(4);
  std::mt19937 rng(3u);
  std::shuffle(scrambled.begin(), scrambled.end(), rng);
  for (size_t i = 0; i < scrambled.size(); ++i) scrambled[i].id = i + 1;  // ids now point at other points
  const LandmarkCheckResult r = check.process(f.gyro(4), true, scrambled);
  EXPECT_FALSE(r.pose_trusted);
  for (const auto& v : r.verdicts) EXPECT_TRUE(v.cam0_consistent && v.cam1_consistent);
  EXPECT_EQ(check.landmarks(), 40u);  // rebuilt from this frame
  const LandmarkCheckResult next = check.process(f.gyro(5), true, f.frame(5));
  EXPECT_FALSE(next.pose_trusted);  // the restarted map is a different map (ids moved): it disagrees again
}

TEST(LandmarkCheck, ForgetsTracksThatEnded) {
  Flight f(30);
  LandmarkCheck check = makeCheck(f);
  check.process(Eigen::Matrix3d::Identity(), false, f.frame(0));
  std::vector<LandmarkObservation> obs = f.frame(1);
  obs.resize(20);
  check.process(f.gyro(1), true, obs);
  EXPECT_EQ(check.landmarks(), 20u);
  check.reset();
  EXPECT_EQ(check.landmarks(), 0u);
}

TEST(LandmarkCheck, NonFiniteObservationsAreIgnoredNotFatal) {
  Flight f(40);
  LandmarkCheck check = makeCheck(f);
  for (int k = 0; k <= 6; ++k) {
    std::vector<LandmarkObservation> obs = f.frame(k);
    obs[3].xy0.x() = std::numeric_limits<double>::quiet_NaN();
    obs[4].xy1.y() = std::numeric_limits<double>::infinity();
    obs[5].depth_m = std::numeric_limits<double>::quiet_NaN();
    const LandmarkCheckResult r = check.process(k ? f.gyro(k) : Eigen::Matrix3d::Identity(), k > 0, obs);
    if (k == 0) continue;
    ASSERT_TRUE(r.pose_trusted) << "frame " << k;
    EXPECT_LT(r.median_residual_px, 0.4);
    EXPECT_FALSE(r.verdicts[3].checked);
    EXPECT_TRUE(r.verdicts[3].cam0_consistent && r.verdicts[3].cam1_consistent);
  }
}

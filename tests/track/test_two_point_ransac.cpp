#include <gtest/gtest.h>

#include "common/math.h"
#include "synth/random.h"
#include "track/two_point_ransac.h"

using lmsckf::track::twoPointRansac;
using lmsckf::track::TwoPointRansacOptions;

namespace {
struct Scene {
  std::vector<Eigen::Vector2d> x_prev, x_cur;
  std::vector<bool> outlier;
};

/// Points 2-10 m ahead; camera moves by (R_cur_prev, t) with pixel noise.
Scene makeScene(const Eigen::Matrix3d& R_cur_prev, const Eigen::Vector3d& t_cur_prev, int n, double outlier_share,
                unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-0.6, 0.6), uz(2.0, 10.0), uo(8.0, 40.0), sign(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.3 / 460.0);  // 0.3 px
  Scene s;
  for (int i = 0; i < n; ++i) {
    const double z = uz(rng);
    const double y = ux(rng) * 0.7 * z;  // y before x: see synth::drawVector3
    const Eigen::Vector3d p_prev(ux(rng) * z, y, z);
    const Eigen::Vector3d p_cur = R_cur_prev * p_prev + t_cur_prev;
    Eigen::Vector2d a = p_prev.head<2>() / p_prev.z(), b = p_cur.head<2>() / p_cur.z();
    a += lmsckf::synth::drawVector2([&] { return noise(rng); });
    b += lmsckf::synth::drawVector2([&] { return noise(rng); });
    const bool out = i < int(outlier_share * n);
    if (out) {
      const double off_px = uo(rng);  // 8-40 px off, drawn before the direction
      b += lmsckf::synth::drawVector2([&] { return sign(rng); }).normalized() * off_px / 460.0;
    }
    s.x_prev.push_back(a);
    s.x_cur.push_back(b);
    s.outlier.push_back(out);
  }
  return s;
}
}  // namespace

TEST(TwoPointRansac, RejectsInjectedOutliersKeepsInliers) {
  const Eigen::Matrix3d R = lmsckf::expSO3(Eigen::Vector3d(0.02, -0.05, 0.01));
  const Eigen::Vector3d t(0.08, 0.01, 0.03);
  const Scene s = makeScene(R, t, 200, 0.2, 3);
  TwoPointRansacOptions opt;
  opt.threshold_norm = 2.0 / 460.0;
  std::mt19937 rng(1);
  const auto r = twoPointRansac(s.x_prev, s.x_cur, R, opt, rng);
  int missed_outliers = 0, lost_inliers = 0;
  for (size_t i = 0; i < s.outlier.size(); ++i) {
    if (s.outlier[i] && r.inlier[i]) ++missed_outliers;
    if (!s.outlier[i] && !r.inlier[i]) ++lost_inliers;
  }
  EXPECT_FALSE(r.static_motion);
  // An outlier displaced along its own epipolar line is undetectable by
  // two-view geometry; with random directions that is rare at 8-40 px.
  EXPECT_LE(missed_outliers, 2) << "of 40 injected";
  EXPECT_LE(lost_inliers, 3) << "of 160";
  // Translation direction recovered (up to sign).
  EXPECT_GT(std::abs(r.t_dir.dot(t.normalized())), 0.99);
}

TEST(TwoPointRansac, StaticCameraRejectsAnythingThatMoved) {
  const Eigen::Matrix3d R = lmsckf::expSO3(Eigen::Vector3d(0.0, 0.03, 0.0));
  const Scene s = makeScene(R, Eigen::Vector3d::Zero(), 100, 0.1, 5);
  TwoPointRansacOptions opt;
  opt.threshold_norm = 2.0 / 460.0;
  opt.static_motion_norm = 0.5 / 460.0;
  std::mt19937 rng(1);
  const auto r = twoPointRansac(s.x_prev, s.x_cur, R, opt, rng);
  EXPECT_TRUE(r.static_motion);
  for (size_t i = 0; i < s.outlier.size(); ++i) EXPECT_EQ(bool(r.inlier[i]), !s.outlier[i]) << i;
}

TEST(TwoPointRansac, WrongRotationPriorFailsManyInliers) {
  // Sanity of the model: the gyro rotation matters (a 3 degree error breaks it).
  const Eigen::Matrix3d R = lmsckf::expSO3(Eigen::Vector3d(0.0, 0.05, 0.0));
  const Scene s = makeScene(R, Eigen::Vector3d(0.05, 0, 0), 100, 0.0, 7);
  TwoPointRansacOptions opt;
  opt.threshold_norm = 1.0 / 460.0;
  std::mt19937 rng(1);
  const auto good = twoPointRansac(s.x_prev, s.x_cur, R, opt, rng);
  const auto bad = twoPointRansac(s.x_prev, s.x_cur, lmsckf::expSO3(Eigen::Vector3d(0.05, 0.05, 0.0)), opt, rng);
  EXPECT_GE(good.inliers, 95);
  EXPECT_LT(bad.inliers, good.inliers);
}

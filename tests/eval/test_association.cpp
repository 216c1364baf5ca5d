#include <gtest/gtest.h>

#include "common/error.h"
#include "eval/association.h"
#include "eval_test_util.h"

namespace lmsckf::eval {
namespace {

Trajectory line(int64_t t0_ns, int64_t dt_ns, size_t n, double v_mps) {
  Trajectory t;
  for (size_t k = 0; k < n; ++k) {
    StampedPose p;
    p.t_ns = t0_ns + static_cast<int64_t>(k) * dt_ns;
    p.p_W_B = Eigen::Vector3d(v_mps * 1e-9 * static_cast<double>(p.t_ns - t0_ns), 0.0, 0.0);
    t.push_back(p);
  }
  return t;
}

TEST(Association, AcceptsWithin20msAndRejectsBeyond) {
  const Trajectory gt = line(0, 5'000'000, 201, 1.0);  // 200 Hz over 1 s
  Trajectory est;
  for (int64_t t_ns : {-19'000'000LL, -21'000'000LL, 500'000'000LL, 1'019'000'000LL, 1'020'000'000LL, 1'020'000'001LL,
                       1'500'000'000LL}) {
    StampedPose p;
    p.t_ns = t_ns;
    est.push_back(p);
  }
  const Association a = associate(est, gt);
  ASSERT_EQ(a.est_total, 7u);
  EXPECT_EQ(a.est_unmatched, 3u);  // -21 ms, 1.020000001 s, 1.5 s
  ASSERT_EQ(a.pairs.size(), 4u);
  EXPECT_EQ(a.pairs[0].t_ns, -19'000'000);
  EXPECT_EQ(a.pairs[0].gt.t_ns, 0);  // outside the GT span: nearest sample, no extrapolation
  EXPECT_EQ(a.pairs[3].t_ns, 1'020'000'000);
  EXPECT_EQ(a.pairs[3].gt.t_ns, 1'000'000'000);
}

TEST(Association, InterpolatesGroundTruthAtEstimateStamp) {
  const Trajectory gt = line(0, 5'000'000, 201, 2.0);  // 2 m/s
  StampedPose e;
  e.t_ns = 402'000'000;  // 2 ms after a GT sample
  const Association interp = associate({e}, gt);
  ASSERT_EQ(interp.pairs.size(), 1u);
  EXPECT_NEAR(interp.pairs[0].gt.p_W_B.x(), 0.804, 1e-12);
  EXPECT_EQ(interp.pairs[0].gt.t_ns, 402'000'000);

  AssociationOptions nearest;
  nearest.mode = AssociationMode::kNearest;
  const Association near = associate({e}, gt, nearest);
  ASSERT_EQ(near.pairs.size(), 1u);
  EXPECT_EQ(near.pairs[0].gt.t_ns, 400'000'000);
  EXPECT_NEAR(near.pairs[0].gt.p_W_B.x(), 0.800, 1e-12);
}

TEST(Association, InterpolationSlerpsOrientation) {
  Trajectory gt(2);
  gt[0].t_ns = 0;
  gt[1].t_ns = 10'000'000;
  gt[1].q_W_B_hamilton = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  const StampedPose p = interpolate(gt, 2'500'000);
  EXPECT_NEAR(Eigen::AngleAxisd(p.q_W_B_hamilton).angle(), 0.05, 1e-12);
  EXPECT_THROW(interpolate(gt, 20'000'000), InputError);
}

TEST(Association, DoesNotInterpolateAcrossGroundTruthDropouts) {
  // GT samples at 0 and 1 s only: an estimate 10 ms after the first uses that sample.
  const Trajectory gt = line(0, 1'000'000'000, 2, 1.0);
  StampedPose e;
  e.t_ns = 10'000'000;
  const Association a = associate({e}, gt);
  ASSERT_EQ(a.pairs.size(), 1u);
  EXPECT_EQ(a.pairs[0].gt.t_ns, 0);
}

TEST(Association, ParsesModes) {
  EXPECT_EQ(parseAssociationMode("nearest"), AssociationMode::kNearest);
  EXPECT_EQ(parseAssociationMode("interpolate"), AssociationMode::kInterpolate);
  EXPECT_THROW(parseAssociationMode("closest"), InputError);
}

}  // namespace
}  // namespace lmsckf::eval

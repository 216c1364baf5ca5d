#include <gtest/gtest.h>

#include "common/error.h"
#include "eval/ate.h"
#include "eval_test_util.h"

namespace lmsckf::eval {
namespace {

using test::addSphericalNoise;
using test::makeFlight;
using test::transformed;

std::vector<PosePair> pairUp(const Trajectory& est, const Trajectory& gt) {
  const Association a = associate(est, gt);
  EXPECT_EQ(a.pairs.size(), est.size());
  return a.pairs;
}

const Eigen::Matrix3d kR =
    (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()) *
     Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
const Eigen::Vector3d kT(1.5, -2.0, 0.7);

// est = T * gt, so the alignment gt <- est is T^-1.
TEST(Alignment, Se3RecoversKnownTransformExactly) {
  const Trajectory gt = makeFlight();
  const AteResult r = computeAte(pairUp(transformed(gt, kR, kT), gt), AlignmentMode::kSe3);
  EXPECT_TRUE(r.alignment.R_gt_est.isApprox(kR.transpose(), 1e-9));
  EXPECT_TRUE(r.alignment.t_gt_est.isApprox(-kR.transpose() * kT, 1e-9));
  EXPECT_DOUBLE_EQ(r.alignment.scale, 1.0);
  EXPECT_LT(r.translation_m.rmse, 1e-9);
  EXPECT_LT(r.rotation_rad.max, 1e-7);
}

TEST(Alignment, Sim3RecoversScale) {
  const Trajectory gt = makeFlight();
  const AteResult r = computeAte(pairUp(transformed(gt, kR, kT, 0.5), gt), AlignmentMode::kSim3);
  EXPECT_NEAR(r.alignment.scale, 2.0, 1e-9);
  EXPECT_TRUE(r.alignment.R_gt_est.isApprox(kR.transpose(), 1e-9));
  EXPECT_LT(r.translation_m.rmse, 1e-9);
  // se3 cannot absorb the scale: a large residual.
  EXPECT_GT(computeAte(pairUp(transformed(gt, kR, kT, 0.5), gt), AlignmentMode::kSe3).translation_m.rmse, 0.5);
}

TEST(Alignment, AteEqualsInjectedNoiseAfterAlignment) {
  const Trajectory gt = makeFlight();
  Trajectory est = transformed(gt, kR, kT);
  addSphericalNoise(est, 0.05, 42);  // every pose exactly 5 cm off, random direction
  for (AlignmentMode mode : {AlignmentMode::kSe3, AlignmentMode::kSim3}) {
    const AteResult r = computeAte(pairUp(est, gt), mode);
    // Alignment may absorb at most 6-7 of the 3N = 6000 noise dimensions.
    EXPECT_NEAR(r.translation_m.rmse, 0.05, 0.05 * 0.01) << toString(mode);
    EXPECT_NEAR(r.translation_m.mean, 0.05, 0.05 * 0.02) << toString(mode);
    EXPECT_LT(r.translation_m.std, 0.005) << toString(mode);
    EXPECT_TRUE(r.alignment.R_gt_est.isApprox(kR.transpose(), 1e-3)) << toString(mode);
    EXPECT_NEAR(r.alignment.scale, 1.0, 1e-3) << toString(mode);
  }
  // Without alignment the error is the transform itself: large.
  EXPECT_GT(computeAte(pairUp(est, gt), AlignmentMode::kNone).translation_m.rmse, 1.0);
}

TEST(Alignment, PosYawRecoversYawAndTranslation) {
  const Trajectory gt = makeFlight();
  const Eigen::Matrix3d R_yaw = Eigen::AngleAxisd(-2.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Trajectory est = transformed(gt, R_yaw, kT);
  addSphericalNoise(est, 0.02, 7);
  const AteResult r = computeAte(pairUp(est, gt), AlignmentMode::kPosYaw);
  EXPECT_TRUE(r.alignment.R_gt_est.isApprox(R_yaw.transpose(), 1e-3));
  EXPECT_NEAR(r.translation_m.rmse, 0.02, 0.02 * 0.01);
  EXPECT_LT(r.rotation_rad.max, 2e-4);  // only the yaw misfit the position noise causes
}

TEST(Alignment, PosYawRefusesToAbsorbRollAndPitch) {
  const Trajectory gt = makeFlight();
  // A 3 degree tilt (roll + pitch) about the trajectory: a VIO gravity error.
  const Eigen::Matrix3d R_tilt =
      (Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  const Trajectory est = transformed(gt, R_tilt, Eigen::Vector3d::Zero());
  const AteResult yaw = computeAte(pairUp(est, gt), AlignmentMode::kPosYaw);
  const AteResult se3 = computeAte(pairUp(est, gt), AlignmentMode::kSe3);
  // The posyaw rotation stays about z only.
  EXPECT_NEAR(yaw.alignment.R_gt_est(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(yaw.alignment.R_gt_est(0, 2), 0.0, 1e-12);
  EXPECT_NEAR(yaw.alignment.R_gt_est(1, 2), 0.0, 1e-12);
  // Orientation error = the tilt angle (0.05 rad) for every pose.
  EXPECT_NEAR(yaw.rotation_rad.mean, 0.05, 2e-3);
  EXPECT_GT(yaw.translation_m.rmse, 0.05);  // ~5 cm per m of spread
  EXPECT_LT(se3.translation_m.rmse, 1e-9);
  EXPECT_LT(se3.rotation_rad.max, 1e-7);
}

TEST(Alignment, RotationErrorIsTheBodyPerturbationAngle) {
  const Trajectory gt = makeFlight(500);
  Trajectory est = gt;
  for (StampedPose& p : est) {
    p.q_W_B_hamilton = p.q_W_B_hamilton * Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  }
  const AteResult r = computeAte(pairUp(est, gt), AlignmentMode::kNone);
  EXPECT_NEAR(r.rotation_rad.rmse, 0.1, 1e-12);
  EXPECT_NEAR(r.rotation_rad.median, 0.1, 1e-12);
  EXPECT_NEAR(r.rotation_rad.std, 0.0, 1e-9);
  EXPECT_LT(r.translation_m.max, 1e-12);
}

TEST(Alignment, RejectsDegenerateInput) {
  std::vector<Eigen::Vector3d> two{Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()};
  EXPECT_THROW(umeyama(two, two, false), InputError);
  std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d::Ones());
  EXPECT_THROW(umeyama(same, same, true), InputError);
  EXPECT_THROW(align(two, same, AlignmentMode::kSe3), InputError);
  EXPECT_THROW(parseAlignmentMode("4dof"), InputError);
  EXPECT_EQ(parseAlignmentMode("posyaw"), AlignmentMode::kPosYaw);
}

}  // namespace
}  // namespace lmsckf::eval

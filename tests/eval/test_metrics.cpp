#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "common/error.h"
#include "eval/evaluate.h"
#include "eval/report.h"
#include "eval_test_util.h"

namespace lmsckf::eval {
namespace {

TEST(Statistics, KnownValues) {
  const ErrorStats s = computeStats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std, as numpy
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(computeStats({5.0, 1.0, 3.0}).median, 3.0);
  EXPECT_EQ(computeStats({}).count, 0u);
}

// Straight line along x at 1 m/s, 100 Hz.
Trajectory straight(double seconds) {
  Trajectory t;
  for (int k = 0; k <= static_cast<int>(seconds * 100); ++k) {
    StampedPose p;
    p.t_ns = static_cast<int64_t>(k) * 10'000'000;
    p.p_W_B = Eigen::Vector3d(0.01 * k, 0.0, 1.0);
    t.push_back(p);
  }
  return t;
}

TEST(Rpe, ScaleDriftGivesKnownRelativeError) {
  const Trajectory gt = straight(12.0);
  Trajectory est = gt;
  for (StampedPose& p : est) p.p_W_B.x() *= 1.1;  // 10 % too long
  const std::vector<PosePair> pairs = associate(est, gt).pairs;
  RpeOptions opt;
  opt.distances_m = {1.0, 5.0, 20.0};
  opt.tolerance_fraction = 1e-3;  // only exact lengths (the default 10 % also takes shorter end pieces)
  const std::vector<RpeResult> r = computeRpe(pairs, opt);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].translation_m.count, 1101u);  // starts 0 .. 11 m
  EXPECT_NEAR(r[0].translation_m.mean, 0.1, 1e-9);
  EXPECT_NEAR(r[0].translation_percent.mean, 10.0, 1e-6);
  EXPECT_NEAR(r[1].translation_m.rmse, 0.5, 1e-9);
  EXPECT_NEAR(r[1].rotation_rad.max, 0.0, 1e-12);
  EXPECT_EQ(r[2].translation_m.count, 0u);  // path is only 12 m
}

TEST(Rpe, YawDriftGivesRotationError) {
  const Trajectory gt = straight(3.0);
  Trajectory est = gt;
  for (size_t k = 0; k < est.size(); ++k) {  // 0.02 rad of yaw per metre
    est[k].q_W_B_hamilton = Eigen::AngleAxisd(0.02 * gt[k].p_W_B.x(), Eigen::Vector3d::UnitZ());
  }
  RpeOptions opt;
  opt.distances_m = {2.0};
  opt.tolerance_fraction = 1e-3;
  const std::vector<RpeResult> r = computeRpe(associate(est, gt).pairs, opt);
  EXPECT_NEAR(r[0].rotation_rad.mean, 0.04, 1e-9);
}

TEST(Coverage, FullPartialAndGaps) {
  const Trajectory gt = straight(10.0);  // span 0 .. 10 s
  Trajectory est;
  for (int k = 0; k <= 200; ++k) {
    StampedPose p;
    p.t_ns = static_cast<int64_t>(k) * 50'000'000;  // 20 Hz, whole span
    est.push_back(p);
  }
  Coverage c = computeCoverage(est, gt);
  EXPECT_NEAR(c.gt_span_s, 10.0, 1e-12);
  EXPECT_NEAR(c.fraction, 1.0, 1e-12);
  EXPECT_NEAR(c.max_gap_s, 0.05, 1e-12);

  // Starts at 2 s (initialization): 80 %, but complete after the first estimate.
  Trajectory late(est.begin() + 40, est.end());
  c = computeCoverage(late, gt);
  EXPECT_NEAR(c.fraction, 0.8025, 1e-9);  // + half a period before the first
  EXPECT_NEAR(c.fraction_after_first, 1.0, 1e-12);
  EXPECT_NEAR(c.first_estimate_delay_s, 2.0, 1e-12);

  // A 1 s hole (4 s .. 5 s): lost, less the half periods on both sides.
  Trajectory holed;
  for (const StampedPose& p : est) {
    if (p.t_ns <= 4'000'000'000 || p.t_ns >= 5'000'000'000) holed.push_back(p);
  }
  c = computeCoverage(holed, gt);
  EXPECT_NEAR(c.fraction, 1.0 - 0.095, 1e-9);
  EXPECT_NEAR(c.max_gap_s, 1.0, 1e-12);
  EXPECT_EQ(computeCoverage({}, gt).fraction, 0.0);
}

TEST(Evaluate, FullSequenceAndMarkdown) {
  const Trajectory gt = test::makeFlight();
  Trajectory est;
  for (size_t k = 0; k < gt.size(); k += 5) est.push_back(gt[k]);  // camera rate
  test::addSphericalNoise(est, 0.03, 3);
  EvaluationOptions opt;
  opt.alignment = AlignmentMode::kSe3;
  const SequenceEvaluation r = evaluateSequence("flight", est, gt, opt);
  EXPECT_EQ(r.pairs, est.size());
  EXPECT_NEAR(r.ate.translation_m.rmse, 0.03, 0.03 * 0.05);
  EXPECT_GT(r.coverage.fraction, 0.99);
  EXPECT_GT(r.gt_path_length_m, 10.0);
  EXPECT_GT(r.gt_position_spread_m, 1.0);
  ASSERT_EQ(r.rpe.size(), 3u);
  EXPECT_GT(r.rpe[0].translation_m.count, 0u);

  std::ostringstream md;
  writeAteMarkdown(md, {r, r}, opt.alignment);
  writeRpeMarkdown(md, {r});
  EXPECT_NE(md.str().find("| flight | 400 | 99.9 | 0.03"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| **mean** |"), std::string::npos);
  std::ostringstream csv;
  writeCsv(csv, {r}, opt.alignment);
  EXPECT_NE(csv.str().find("flight,se3,400,"), std::string::npos) << csv.str();
}

TEST(Evaluate, TooFewAssociatedPosesIsAnError) {
  const Trajectory gt = test::makeFlight(100);
  Trajectory est = gt;
  for (StampedPose& p : est) p.t_ns += 60'000'000'000;  // a minute off: nothing associates
  try {
    evaluateSequence("shifted", est, gt);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shifted: only 0 of 100"), std::string::npos) << e.what();
  }
}

TEST(Evaluate, StaticDriftFromStart) {
  Trajectory t(3);
  t[1].p_W_B = Eigen::Vector3d(0.01, 0.0, 0.0);
  t[2].p_W_B = Eigen::Vector3d(0.0, 0.0, -0.015);
  EXPECT_DOUBLE_EQ(maxDisplacementFromStart(t), 0.015);
}

}  // namespace
}  // namespace lmsckf::eval

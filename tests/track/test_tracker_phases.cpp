// Each phase of the stereo tracker alone (frame_context.h), on a pinhole rig
// with known motion: temporal tracking under a pure rotation, birth and
// pruning, stereo matching against the right image and against an unrelated
// one, and the landmark check on exact and corrupted observations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "common/math.h"
#include "synthetic_rig.h"
#include "track/phase_birth.h"
#include "track/phase_landmarks.h"
#include "track/phase_stereo.h"
#include "track/phase_temporal.h"

using namespace lmsckf;
using namespace lmsckf::track;

namespace {

struct Rig {
  StereoCalibration calib = test::pinholeRig();
  cv::Mat texture = test::proceduralTexture(752, 480, 11);
  TrackerConfig config;
  Klt klt{config};

  /// cam0 (and cam1, the same image: points at infinity) rotated by R from frame 0.
  cv::Mat warp(const Eigen::Matrix3d& R) const {
    cv::Mat out;
    cv::warpPerspective(texture, out, test::rotationHomography(calib.cam0.model, R), texture.size(), cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, cv::Scalar(110));
    return out;
  }
  StereoImages images(const cv::Mat& img, int64_t t_ns, const cv::Mat& right) const {
    StereoImages s;
    s.t_ns = t_ns;
    s.cam0 = img;
    s.cam1 = right;
    return s;
  }
};

/// Candidates of frame `img` from the birth phase alone.
std::vector<Track> bornTracks(const Rig& rig, const cv::Mat& img) {
  std::vector<cv::Mat> pyr0, pyr1;
  rig.klt.buildPyramid(img, pyr0, true);
  FrameContext ctx(rig.images(img, 0, cv::Mat()), 0, pyr0, pyr1);
  BirthPhase birth(rig.calib, rig.config);
  birth.detect(ctx);
  return ctx.tracks;
}

}  // namespace

TEST(TrackerPhases, BirthDetectsCandidatesWithPatchesAndBlocksUnmatchedSpots) {
  Rig rig;
  const cv::Mat img = rig.warp(Eigen::Matrix3d::Identity());
  std::vector<cv::Mat> pyr0, pyr1;
  rig.klt.buildPyramid(img, pyr0, true);
  BirthPhase birth(rig.calib, rig.config);
  FrameContext ctx(rig.images(img, 0, cv::Mat()), 0, pyr0, pyr1);
  birth.detect(ctx);
  ASSERT_GT(ctx.tracks.size(), 150u);
  EXPECT_EQ(ctx.stats.detected, int(ctx.tracks.size()));
  for (const Track& t : ctx.tracks) {
    EXPECT_EQ(t.id, 0u);
    EXPECT_EQ(t.age, 1u);
    EXPECT_TRUE(t.birth_patch != nullptr);
    EXPECT_NEAR((rig.calib.cam0.model.normalizedToPixel(t.xy0) - toEigen(t.uv0)).norm(), 0.0, 1e-3);
  }
  // Every spot blocked: the next frame's detection (same image, no tracks) finds none of them.
  FrameContext next(rig.images(img, 1, cv::Mat()), 1, pyr0, pyr1);
  next.unmatched_new.clear();
  for (const Track& t : ctx.tracks) ctx.unmatched_new.push_back(t.uv0);
  birth.block(ctx);
  birth.detect(next);
  for (const Track& n : next.tracks)
    for (const Track& t : ctx.tracks)
      EXPECT_GE(std::hypot(n.uv0.x - t.uv0.x, n.uv0.y - t.uv0.y), rig.config.min_distance_px);
}

TEST(TrackerPhases, BirthPruneKeepsTheLongestTracksPerCell) {
  Rig rig;
  std::vector<cv::Mat> none;
  FrameContext ctx(rig.images(rig.texture, 0, cv::Mat()), 0, none, none);
  for (int i = 0; i < 30; ++i) {  // all in the top-left cell
    Track t;
    t.id = uint64_t(i + 1);
    t.age = uint32_t(i + 1);
    t.uv0 = cv::Point2f(20.f + 2.f * float(i), 20.f);
    ctx.tracks.push_back(t);
  }
  BirthPhase(rig.calib, rig.config).prune(ctx);
  ASSERT_EQ(int(ctx.tracks.size()), rig.config.grid_max_per_cell);
  EXPECT_EQ(ctx.stats.pruned_grid, 30 - rig.config.grid_max_per_cell);
  for (const Track& t : ctx.tracks) EXPECT_GT(int(t.age), 30 - rig.config.grid_max_per_cell);
}

TEST(TrackerPhases, TemporalFollowsAPureRotationWithAndWithoutThePrior) {
  Rig rig;
  const Eigen::Matrix3d R = expSO3(Eigen::Vector3d(0.01, 0.04, 0.015));  // ~2.5 deg: several px of motion
  const cv::Mat img_prev = rig.warp(Eigen::Matrix3d::Identity()), img_cur = rig.warp(R);
  PreviousFrame prev;
  prev.valid = true;
  rig.klt.buildPyramid(img_prev, prev.pyr0, true);
  prev.tracks = bornTracks(rig, img_prev);
  for (size_t i = 0; i < prev.tracks.size(); ++i) prev.tracks[i].id = i + 1;
  ASSERT_GT(prev.tracks.size(), 150u);
  std::vector<cv::Mat> pyr0, pyr1;
  rig.klt.buildPyramid(img_cur, pyr0, true);
  for (const bool with_prior : {true, false}) {
    SCOPED_TRACE(with_prior ? "prior" : "no prior");
    FrameContext ctx(rig.images(img_cur, 50'000'000, cv::Mat()), 1, pyr0, pyr1);
    ctx.prior.valid = with_prior;
    if (with_prior) ctx.prior.R_C0cur_C0prev = ctx.prior.R_C1cur_C1prev = R;
    std::mt19937 rng(1);
    TemporalPhase(rig.calib, rig.config).run(prev, ctx, rng);
    EXPECT_EQ(ctx.stats.tracks_in, int(prev.tracks.size()));
    EXPECT_GT(ctx.tracks.size(), prev.tracks.size() * 8 / 10);
    EXPECT_EQ(ctx.stats.tracked, int(ctx.tracks.size()));
    std::vector<double> err;
    for (const Track& t : ctx.tracks) {
      EXPECT_EQ(t.age, 2u);
      // Truth: the first-frame bearing rotated into the current camera.
      const Track& p = prev.tracks[t.id - 1];
      const Eigen::Vector3d b = R * p.xy0.homogeneous();
      const Eigen::Vector2d truth = rig.calib.cam0.model.normalizedToPixel(b.head<2>() / b.z());
      err.push_back((toEigen(t.uv0) - truth).norm());
      EXPECT_LT(err.back(), 1.0) << "track " << t.id;
    }
    std::nth_element(err.begin(), err.begin() + long(err.size() / 2), err.end());
    EXPECT_LT(err[err.size() / 2], 0.1);
    // The prior predicts the motion; without it KLT starts at the old pixel.
    if (with_prior) {
      EXPECT_LT(ctx.stats.prediction_error_px_median, 0.3);
    } else {
      EXPECT_GT(ctx.stats.prediction_error_px_median, 5.0);
    }
  }
}

TEST(TrackerPhases, TemporalRetriesWhatItsFewLevelsLoseThroughTheWholePyramid) {
  // Without a prior the image moves ~25 px: more than KLT on levels 0-1 (klt_temporal_levels, the default)
  // follows; the tracks it loses are tracked again through the whole pyramid. A pyramid of two levels
  // alone (nothing to retry on) loses most of them.
  Rig rig;
  const Eigen::Matrix3d R = expSO3(Eigen::Vector3d(0.01, 0.05, 0.01));
  const cv::Mat img_prev = rig.warp(Eigen::Matrix3d::Identity()), img_cur = rig.warp(R);
  PreviousFrame prev;
  prev.valid = true;
  prev.tracks = bornTracks(rig, img_prev);
  for (size_t i = 0; i < prev.tracks.size(); ++i) prev.tracks[i].id = i + 1;
  ASSERT_GT(prev.tracks.size(), 150u);
  ASSERT_LT(rig.config.klt_temporal_levels, rig.config.pyramid_levels);
  for (const int pyramid_levels : {rig.config.pyramid_levels, rig.config.klt_temporal_levels}) {
    SCOPED_TRACE(pyramid_levels);
    TrackerConfig config = rig.config;
    config.pyramid_levels = pyramid_levels;
    const Klt klt(config);
    klt.buildPyramid(img_prev, prev.pyr0, true);
    std::vector<cv::Mat> pyr0, pyr1;
    klt.buildPyramid(img_cur, pyr0, true);
    FrameContext ctx(rig.images(img_cur, 50'000'000, cv::Mat()), 1, pyr0, pyr1);
    std::mt19937 rng(1);
    TemporalPhase(rig.calib, config).run(prev, ctx, rng);
    EXPECT_GT(ctx.stats.prediction_error_px_median, 20.0);
    size_t good = 0;
    for (const Track& t : ctx.tracks) {
      const Eigen::Vector3d b = R * prev.tracks[t.id - 1].xy0.homogeneous();
      good += (toEigen(t.uv0) - rig.calib.cam0.model.normalizedToPixel(b.head<2>() / b.z())).norm() < 1.0;
    }
    if (pyramid_levels > config.klt_temporal_levels) {
      EXPECT_GT(good, prev.tracks.size() * 3 / 4);
      EXPECT_GE(good + 2, ctx.tracks.size());  // at most two tracks off
    } else {
      EXPECT_LT(good, prev.tracks.size() / 2);
    }
  }
}

TEST(TrackerPhases, TemporalRotationPriorConjugatesTheGyroIntoEachCamera) {
  Rig rig;
  const Eigen::Vector3d w_C0(0.2, 0.9, 0.3);
  GyroIntegrator gyro(1000, 0.025);
  const Eigen::Vector3d w_I = rig.calib.T_C0_I().rotation().transpose() * w_C0;
  for (int64_t t = 0; t <= 100'000'000; t += 5'000'000) {
    ImuSample s;
    s.t_ns = t;
    s.gyro_radps = w_I;
    gyro.add(s);
  }
  TrackerStats stats;
  const RotationPrior p = TemporalPhase(rig.calib, rig.config).rotationPrior(gyro, 0, 50'000'000, stats);
  ASSERT_TRUE(p.valid);
  EXPECT_TRUE(stats.prior_used);
  EXPECT_LT((p.R_C0cur_C0prev - expSO3(-w_C0 * 0.05)).norm(), 1e-9);
  EXPECT_NEAR(stats.prior_rotation_deg, w_C0.norm() * 0.05 * 180.0 / M_PI, 1e-6);
  // Past the buffer: an IMU gap, no prior.
  const RotationPrior gap = TemporalPhase(rig.calib, rig.config).rotationPrior(gyro, 50'000'000, 200'000'000, stats);
  EXPECT_FALSE(gap.valid);
  EXPECT_TRUE(stats.imu_gap);
  EXPECT_TRUE(gap.R_C0cur_C0prev.isIdentity());
}

TEST(TrackerPhases, StereoMatchesTheRightImageAndReportsUnmatchedCandidates) {
  Rig rig;
  const cv::Mat img = rig.warp(Eigen::Matrix3d::Identity());
  const cv::Mat unrelated = test::proceduralTexture(752, 480, 99);
  std::vector<cv::Mat> pyr0, pyr1, pyr_unrelated;
  rig.klt.buildPyramid(img, pyr0, true);
  rig.klt.buildPyramid(img, pyr1, false);
  rig.klt.buildPyramid(unrelated, pyr_unrelated, false);
  const std::vector<Track> born = bornTracks(rig, img);
  StereoPhase stereo(rig.calib, rig.config);
  std::mt19937 rng(1);

  FrameContext ctx(rig.images(img, 0, img), 0, pyr0, pyr1);
  ctx.tracks = born;
  stereo.run(ctx, rng);
  EXPECT_EQ(ctx.stats.stereo_attempted, int(born.size()));
  EXPECT_GT(ctx.stats.stereo_matched, int(born.size()) * 9 / 10);
  EXPECT_EQ(ctx.tracks.size(), size_t(ctx.stats.stereo_matched));  // require_stereo_for_new
  EXPECT_EQ(ctx.unmatched_new.size(), born.size() - ctx.tracks.size());
  EXPECT_LT(ctx.stats.stereo_epipolar_px_median, 0.1);
  for (const Track& t : ctx.tracks) {
    ASSERT_TRUE(t.has_cam1);
    EXPECT_LT(std::hypot(t.uv1.x - t.uv0.x, t.uv1.y - t.uv0.y), 0.3);  // the same image: zero disparity
    EXPECT_EQ(t.depth_m, 0.0);                                         // ... a far point
  }

  FrameContext bad(rig.images(img, 0, unrelated), 0, pyr0, pyr_unrelated);
  bad.tracks = born;
  stereo.run(bad, rng);
  EXPECT_LT(bad.stats.stereo_matched, int(born.size()) / 20);
  EXPECT_GT(bad.unmatched_new.size(), born.size() * 9 / 10);

  // No right image: nothing matched, nothing removed.
  FrameContext mono(rig.images(img, 0, cv::Mat()), 0, pyr0, pyr1);
  mono.tracks = born;
  stereo.run(mono, rng);
  EXPECT_EQ(mono.tracks.size(), born.size());
  EXPECT_EQ(mono.stats.stereo_attempted, 0);
}

TEST(TrackerPhases, LandmarksEndTracksThatLeaveTheirPoint) {
  Rig rig;
  // 40 points 2-4 m in front of a still rig (cam1 11 cm along cam0 x).
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-0.6, 0.6), z(2.0, 4.0);
  std::vector<Eigen::Vector3d> p_C0(40);
  for (auto& p : p_C0) {
    const double depth_m = z(gen);  // z, y, x: see synth::drawVector3
    const double y = u(gen) * 0.6;
    p = Eigen::Vector3d(u(gen), y, depth_m);
  }
  const double f = rig.calib.cam0.model.fu();
  auto observe = [&](FrameContext& ctx) {
    for (size_t i = 0; i < p_C0.size(); ++i) {
      Track t;
      t.id = i + 1;
      t.age = 3;
      t.xy0 = p_C0[i].head<2>() / p_C0[i].z();
      t.has_cam1 = true;
      t.xy1 = Eigen::Vector2d(p_C0[i].x() - 0.11, p_C0[i].y()) / p_C0[i].z();
      t.depth_m = p_C0[i].z();
      ctx.tracks.push_back(t);
    }
    ctx.stats.stereo_matched = int(p_C0.size());
    ctx.prior.valid = true;
  };
  LandmarkPhase phase(rig.calib, rig.config);
  std::vector<cv::Mat> none;
  for (int k = 0; k < 3; ++k) {
    FrameContext ctx(rig.images(rig.texture, k, cv::Mat()), uint64_t(k), none, none);
    observe(ctx);
    phase.run(ctx);
    EXPECT_EQ(ctx.tracks.size(), p_C0.size());
    EXPECT_EQ(ctx.stats.rejected_landmark_cam0 + ctx.stats.rejected_landmark_cam1, 0);
  }
  FrameContext ctx(rig.images(rig.texture, 3, cv::Mat()), 3, none, none);
  observe(ctx);
  ctx.tracks[4].xy0.x() += 5.0 / f;  // cam0 slid 5 px: the track ends
  ctx.tracks[9].xy1.x() += 5.0 / f;  // a disparity 5 px off: only the cam1 observation goes
  phase.run(ctx);
  EXPECT_TRUE(ctx.stats.landmark_pose_trusted);
  EXPECT_EQ(ctx.stats.rejected_landmark_cam0, 1);
  EXPECT_EQ(ctx.stats.rejected_landmark_cam1, 1);
  ASSERT_EQ(ctx.tracks.size(), p_C0.size() - 1);
  EXPECT_EQ(ctx.stats.stereo_matched, int(p_C0.size()) - 2);
  for (const Track& t : ctx.tracks) {
    EXPECT_NE(t.id, 5u);
    if (t.id == 10) {
      EXPECT_FALSE(t.has_cam1);
      EXPECT_NEAR(t.depth_m, p_C0[9].z(), 0.05);  // the next match is seeded from the landmark
    }
  }
}

TEST(TrackerPhases, BirthFastThresholdFollowsTheNoise) {
  Rig rig;
  EXPECT_EQ(BirthPhase(rig.calib, rig.config).fastThreshold(1.2), rig.config.fast_threshold);  // off by default
  rig.config.fast_noise_factor = 4.0;
  const BirthPhase birth(rig.calib, rig.config);
  EXPECT_EQ(birth.fastThreshold(1.24), 5);                             // a dark raw frame
  EXPECT_EQ(birth.fastThreshold(0.3), rig.config.fast_threshold_min);  // floor
  EXPECT_EQ(birth.fastThreshold(20.0), rig.config.fast_threshold);     // an enhanced frame: never above
  // On a darkened copy of the texture (contrast / 25) the lower threshold finds corners the fixed one misses.
  cv::Mat dark;
  rig.warp(Eigen::Matrix3d::Identity()).convertTo(dark, -1, 1.0 / 25.0, 2.0);
  std::vector<cv::Mat> pyr0, pyr1;
  rig.klt.buildPyramid(dark, pyr0, true);
  size_t found[2];
  for (const double k : {0.0, 4.0}) {
    rig.config.fast_noise_factor = k;
    BirthPhase b(rig.calib, rig.config);
    FrameContext ctx(rig.images(dark, 0, cv::Mat()), 0, pyr0, pyr1);
    ctx.noise_sigma0 = 1.2;
    b.detect(ctx);
    found[k > 0.0] = ctx.tracks.size();
  }
  EXPECT_LT(found[0], 10u) << found[1];
  EXPECT_GT(found[1], 20u) << found[0];  // 0 vs 28 when written
}

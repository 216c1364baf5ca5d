// A new feature's first stereo match in noise (epipolar_search.h, the
// stereo phase's stereo_search and zncc_noise_from_stereo): a fronto-parallel
// plane close to the rig (large disparity) under strong low-pass noise, where
// KLT from the default seed (infinity) fails, and an unrelated right image,
// which must not be matched.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "synthetic_rig.h"
#include "track/epipolar_search.h"
#include "track/phase_birth.h"
#include "track/phase_stereo.h"

using namespace lmsckf;
using namespace lmsckf::track;

namespace {

constexpr double kDepthM = 0.6;  // disparity f b / z = 460 * 0.11 / 0.6 = 84.3 px

/// A view of the plane (shifted left by shift_px: cam1) with noise blurred by 1.5 px, total sigma `sigma`.
cv::Mat noisyView(const cv::Mat& tex, double shift_px, double sigma, unsigned seed) {
  return test::withLowPassNoise(tex, shift_px, sigma, 1.5, seed);
}

struct Pair {
  StereoCalibration calib = test::pinholeRig();
  double disparity_px = calib.cam1.model.fu() * 0.11 / kDepthM;
  cv::Mat tex = test::proceduralTexture(752, 480, 3);
  cv::Mat left = noisyView(tex, 0.0, 6.0, 1), right = noisyView(tex, disparity_px, 6.0, 2);
};

/// Matches the corners of `left` in `right` with a fresh stereo phase; returns the matched tracks.
std::vector<Track> match(const Pair& p, const TrackerConfig& config, const cv::Mat& right, TrackerStats* stats) {
  Klt klt(config);
  std::vector<cv::Mat> pyr0, pyr1;
  klt.buildPyramid(p.left, pyr0, true);
  klt.buildPyramid(right, pyr1, config.stereo_new_lr_check_px > 0.0);
  StereoImages images;
  images.cam0 = p.left;
  images.cam1 = right;
  FrameContext ctx(images, 0, pyr0, pyr1);
  BirthPhase(p.calib, config).detect(ctx);
  // Candidates away from the left border, so that every one is visible in cam1.
  std::vector<Track> candidates;
  for (const Track& t : ctx.tracks)
    if (t.uv0.x > p.disparity_px + 20.0) candidates.push_back(t);
  ctx.tracks = candidates;
  EXPECT_GT(ctx.tracks.size(), 60u);
  std::mt19937 rng(1);
  StereoPhase(p.calib, config).run(ctx, rng);
  *stats = ctx.stats;
  return ctx.tracks;
}

int withinHalfPixel(const std::vector<Track>& tracks, double disparity_px) {
  int n = 0;
  for (const Track& t : tracks)
    n += std::abs(double(t.uv0.x - t.uv1.x) - disparity_px) < 0.5 && std::abs(t.uv0.y - t.uv1.y) < 0.5;
  return n;
}

TrackerConfig searchConfig() {
  TrackerConfig c;
  c.new_min_signal_share = 0.0;  // the test is the match, not the birth
  c.stereo_search.level = 1;
  c.stereo_search.min_zncc = 0.0;
  return c;
}

}  // namespace

TEST(EpipolarSearch, FindsTheTrueDisparityAlongTheCurve) {
  Pair p;
  const cv::Mat clean_right = noisyView(p.tex, p.disparity_px, 0.0, 2), clean_left = noisyView(p.tex, 0.0, 0.0, 1);
  Klt klt(searchConfig());
  std::vector<cv::Mat> pyr0, pyr1;
  klt.buildPyramid(clean_left, pyr0, false);
  klt.buildPyramid(clean_right, pyr1, false);
  StereoSearchConfig sc = searchConfig().stereo_search;
  const Eigen::Isometry3d T = p.calib.T_C1_C0();
  EpipolarSearch search(p.calib.cam1.model, T.rotation(), T.translation(), sc);
  int good = 0, n = 0;
  for (int v = 60; v < 420; v += 40)
    for (int u = 200; u < 700; u += 50) {
      const cv::Point2f uv0{float(u), float(v)};
      const EpipolarMatch m = search.search(Klt::level(pyr0, 1), Klt::level(pyr1, 1), uv0,
                                            p.calib.cam0.model.pixelToNormalized(Eigen::Vector2d(u, v)));
      ASSERT_TRUE(m.found);
      ++n;
      // One level-1 sample is 2 px; the parabola brings it to about one.
      good += std::abs(double(uv0.x - m.uv1.x) - p.disparity_px) < 1.0 && std::abs(m.uv1.y - uv0.y) < 0.01;
    }
  EXPECT_GT(good, n * 9 / 10);
}

TEST(EpipolarSearch, FirstMatchInLowPassNoiseWhereKltFromInfinityFails) {
  Pair p;
  TrackerStats old_stats, new_stats;
  TrackerConfig old_config;
  old_config.new_min_signal_share = 0.0;
  old_config.stereo_search.level = 0;  // KLT from the default seed (infinity) through the whole pyramid
  const std::vector<Track> old_matches = match(p, old_config, p.right, &old_stats);
  const std::vector<Track> new_matches = match(p, searchConfig(), p.right, &new_stats);
  const int attempted = new_stats.stereo_attempted;
  // KLT from infinity must travel 84 px (10.5 px on level 3, beyond its 7 px half window).
  EXPECT_LT(withinHalfPixel(old_matches, p.disparity_px), attempted / 10);
  EXPECT_GT(withinHalfPixel(new_matches, p.disparity_px), attempted * 6 / 10);
  // What is matched is right: within half a pixel of the true disparity.
  EXPECT_GE(withinHalfPixel(new_matches, p.disparity_px), int(new_matches.size()) * 9 / 10);
}

TEST(EpipolarSearch, RefusesAnUnrelatedRightImage) {
  Pair p;
  const cv::Mat unrelated = noisyView(test::proceduralTexture(752, 480, 99), 0.0, 6.0, 2);
  TrackerStats stats;
  const std::vector<Track> matches = match(p, searchConfig(), unrelated, &stats);
  EXPECT_LT(int(matches.size()), stats.stereo_attempted / 20);
  // With the search level's own ZNCC test the search itself rejects most.
  TrackerConfig gated = searchConfig();
  gated.stereo_search.min_zncc = 0.9;
  match(p, gated, unrelated, &stats);
  EXPECT_GT(stats.rejected_stereo_search, stats.stereo_attempted / 2);
}

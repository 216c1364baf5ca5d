#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "enhance/enhancement_evaluation.h"
#include "enhance/image_quality.h"
#include "enhance/stereo_enhancer.h"
#include "enhance/tone_mapping.h"
#include "test_enhance_data.h"

using namespace lmsckf;
using namespace lmsckf::enhance;

namespace {

// Median (nearest rank) of an 8-bit image.
int median8(const cv::Mat& img) {
  std::vector<uint8_t> v(img.begin<uint8_t>(), img.end<uint8_t>());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// A "dark frame with a few lights" in g = exp(h) - 1: 98 % of the values in
// [0.5, 3], 2 % in [40, 60] (what memorial0068 looks like after the filter).
cv::Mat darkWithLights(unsigned seed) {
  cv::Mat g(200, 300, CV_64F);
  cv::RNG rng(seed);
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.cols; ++x)
      g.at<double>(y, x) = rng.uniform(0.0, 1.0) < 0.02 ? rng.uniform(40.0, 60.0) : rng.uniform(0.5, 3.0);
  return g;
}

}  // namespace

TEST(ToneMapping, LinearStretchPutsADarkFrameWithLightsIntoTheLowestLevels) {
  // The diagnosis of memorial0068 in numbers: the lights set g_hi, the rest
  // lands in the bottom 5 % of the 8-bit range.
  const cv::Mat g = darkWithLights(1);
  const Stretch s = percentileStretch({g}, 0.5, 99.5);
  EXPECT_DOUBLE_EQ(s.gamma, 1.0);
  EXPECT_LE(median8(applyStretch(g, s)), 10);
}

TEST(ToneMapping, LiftMapsThePooledMedianToTheTarget) {
  const cv::Mat a = darkWithLights(2), b = darkWithLights(3);
  const Stretch s = percentileStretch({a, b}, 0.5, 99.5, 96.0);
  EXPECT_LT(s.gamma, 1.0);
  EXPECT_GE(s.gamma, kMinGamma);
  cv::Mat both;
  cv::vconcat(applyStretch(a, s), applyStretch(b, s), both);
  EXPECT_NEAR(median8(both), 96, 1);
  // The percentiles are those of the plain stretch: only the curve between them changes.
  const Stretch plain = percentileStretch({a, b}, 0.5, 99.5);
  EXPECT_DOUBLE_EQ(s.g_lo, plain.g_lo);
  EXPECT_DOUBLE_EQ(s.g_hi, plain.g_hi);
}

TEST(ToneMapping, LiftNeverDarkens) {
  Stretch s;
  s.g_lo = 0;
  s.g_hi = 10;
  EXPECT_DOUBLE_EQ(liftGamma(s, 6.0, 96.0), 1.0);  // median already at 153 > 96
  EXPECT_DOUBLE_EQ(liftGamma(s, 2.0, 0.0), 1.0);   // off
  EXPECT_DOUBLE_EQ(liftGamma(s, -1.0, 96.0), kMinGamma);
  EXPECT_NEAR(liftGamma(s, 2.0, 96.0), std::log(96.0 / 255.0) / std::log(0.2), 1e-12);
}

TEST(ToneMapping, CodeTableEqualsThePerCodeMapping) {
  // buildCodeLut solves for the 255 code thresholds; it must equal evaluating
  // round(255 t^gamma) at every code (up to exact ties, none expected).
  HomomorphicParams p;
  const FastHomomorphic f(p);
  for (double gamma : {1.0, 0.45, 0.19}) {
    Stretch s;
    s.g_lo = 0.0127;
    s.g_hi = 51.9;
    s.gamma = gamma;
    std::vector<uint8_t> lut;
    buildCodeLut(f, s, lut);
    ASSERT_EQ(lut.size(), static_cast<size_t>(FastHomomorphic::kCodes));
    int differ = 0;
    for (int q = 0; q < FastHomomorphic::kCodes; ++q) {
      const double g = std::expm1(f.codeToLog(q));
      const cv::Mat one(1, 1, CV_64F, cv::Scalar(g));
      const int expected = applyStretch(one, s).at<uint8_t>(0, 0);
      differ += std::abs(expected - lut[q]) > 0;
      ASSERT_LE(std::abs(expected - lut[q]), 1) << "code " << q << " gamma " << gamma;
    }
    EXPECT_LE(differ, 2) << "gamma " << gamma;
  }
}

TEST(ToneMapping, FastAndReferenceLiftAgreeOnARealDarkFrame) {
  // Darkened real EuRoC frame with the lift on: same gamma (from the code
  // histogram of every 2nd row/column vs the exact median), PSNR >= 35 dB.
  const cv::Mat bright = cv::imread(test::excerptImages(0).at(0), cv::IMREAD_GRAYSCALE);
  const cv::Mat dark = test::darkenImage(bright, 0.08, 1.5, 5);
  EnhanceConfig cfg;
  cfg.mode = Mode::kCombined;
  cfg.homomorphic.median_target = 128;  // high enough that the lift is active on this frame
  StereoEnhancer fast(cfg);
  const cv::Mat out = fast.processImage(dark);
  const double gamma_fast = fast.lastStats().stretch.gamma;
  EnhanceConfig ref_cfg = cfg;
  ref_cfg.mode = Mode::kReference;
  StereoEnhancer ref(ref_cfg);
  const cv::Mat out_ref = ref.processImage(dark);
  EXPECT_LT(gamma_fast, 1.0);
  EXPECT_NEAR(gamma_fast, ref.lastStats().stretch.gamma, 0.01);
  EXPECT_GE(psnr(out, out_ref), 35.0);
  std::printf("gamma fast %.4f reference %.4f, combined PSNR fast vs reference %.2f dB\n", gamma_fast,
              ref.lastStats().stretch.gamma, psnr(out, out_ref));
}

// Issue 4 on the real frame that failed: memorial0068 (mean grey 28.5, film
// scan), reference 0061, 8 px crop. With the default mapping the combined
// output has >= 4x the FAST corners (threshold 20) of the original and a
// higher SSIM against the bright reference (docs/enhance.md has the table).
TEST(ToneMapping, Memorial0068ReachesFourTimesTheCorners) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const std::string dir = shared + "/exposure_ladders/memorial/memorial/";
  const cv::Mat dark_bgr = cv::imread(dir + "memorial0068.png", cv::IMREAD_COLOR);
  const cv::Mat ref_bgr = cv::imread(dir + "memorial0061.png", cv::IMREAD_COLOR);
  if (dark_bgr.empty() || ref_bgr.empty()) GTEST_SKIP() << "memorial ladder not present";
  const cv::Rect crop(8, 8, dark_bgr.cols - 16, dark_bgr.rows - 16);
  const cv::Mat dark = rgbToGrayMatlab(dark_bgr)(crop).clone();
  const cv::Mat ref = rgbToGrayMatlab(ref_bgr)(crop).clone();
  EvaluationOptions opt;
  opt.with_reference_path = false;
  const std::vector<MethodResult> r = evaluateMethods(dark, ref, EnhanceConfig{}, opt);
  ASSERT_EQ(r[0].method, "original");
  ASSERT_EQ(r[3].method, "combined");
  std::printf("memorial0068: original %d corners SSIM %.3f, combined %d corners (x%.2f, real share %.3f) SSIM %.3f\n",
              r[0].corners, r[0].ssim, r[3].corners, static_cast<double>(r[3].corners) / r[0].corners, r[3].realShare(),
              r[3].ssim);
  EXPECT_GE(r[3].corners, 4 * r[0].corners);
  EXPECT_GT(r[3].ssim, r[0].ssim);
}

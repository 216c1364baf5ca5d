// Mode::kNoiseAware (noise suppression, noise-adapted CLAHE clip, per-pair
// decision), its building blocks and the darkening model, on real bundled EuRoC
// frames darkened with a simulated sensor (the TUNING family's construction).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "common/error.h"
#include "enhance/darkening.h"
#include "enhance/image_quality.h"
#include "enhance/noise_suppression.h"
#include "enhance/stereo_enhancer.h"
#include "test_enhance_data.h"

using namespace lmsckf;
using namespace lmsckf::enhance;

namespace {

cv::Mat excerpt(int cam, size_t i) {
  return cv::imread(test::excerptImages(cam).at(i), cv::IMREAD_GRAYSCALE);
}

// The dark sensor of the issue: mean grey ~9, noise sigma ~2.5.
DarkeningModel darkSensor() {
  DarkeningModel m;
  m.gain = 0.065;
  m.read_sigma = 1.5;
  m.shot_dn = 0.5;
  return m;
}

StereoImages darkPair(const DarkeningModel& m, unsigned seed) {
  StereoImages p;
  p.cam0 = darkenImage(excerpt(0, 0), m, seed);
  p.cam1 = darkenImage(excerpt(1, 0), m, seed + 1000);
  return p;
}

/// Dark and flat, noise only (a lens cap): no signal to enhance.
StereoImages lensCapPair() {
  StereoImages cap;
  cap.cam0 = cv::Mat(480, 752, CV_8UC1);
  cap.cam1 = cv::Mat(480, 752, CV_8UC1);
  cv::randn(cap.cam0, 8, 2.5);
  cv::randn(cap.cam1, 8, 2.5);
  return cap;
}

EnhanceConfig withMode(Mode mode) {
  EnhanceConfig c;
  c.mode = mode;
  return c;
}

// Standard deviation of the output noise of `mode` on the dark pair: the same
// scene under two independent noise draws, std(out_a - out_b) / sqrt(2)
// (cam0; the scene and the tone curves are the same in both draws).
double outputNoiseStd(Mode mode, const DarkeningModel& m) {
  StereoEnhancer e(withMode(mode));
  const cv::Mat a = e.process(darkPair(m, 1)).cam0.clone();
  const cv::Mat b = e.process(darkPair(m, 7)).cam0.clone();
  cv::Mat d;
  cv::subtract(a, b, d, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(d, mean, sd);
  return sd[0] / std::sqrt(2.0);
}

}  // namespace

TEST(Darkening, ReadNoiseOnlyIsTheEarlierModelAndShotNoiseAddsVariance) {
  const cv::Mat flat(200, 200, CV_8UC1, cv::Scalar(100));
  DarkeningModel m;
  m.gain = 0.5;
  m.read_sigma = 1.0;
  cv::Scalar mean, sd;
  cv::meanStdDev(darkenImage(flat, m, 3), mean, sd);
  EXPECT_NEAR(mean[0], 50.0, 0.05);
  EXPECT_NEAR(sd[0], std::sqrt(1.0 + 1.0 / 12), 0.03);  // read noise + rounding
  m.shot_dn = 0.5;                                      // variance 1 + 0.5 * 50 = 26
  cv::meanStdDev(darkenImage(flat, m, 3), mean, sd);
  EXPECT_NEAR(mean[0], 50.0, 0.1);
  EXPECT_NEAR(sd[0], std::sqrt(26.0 + 1.0 / 12), 0.1);
  // Same seed, same image; another seed, another one.
  EXPECT_EQ(cv::norm(darkenImage(flat, m, 3), darkenImage(flat, m, 3), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(darkenImage(flat, m, 3), darkenImage(flat, m, 4), cv::NORM_INF), 0.0);
}

TEST(Darkening, ParsesAndRejectsWithTheSourceNamed) {
  const DarkeningModel m = parseDarkening("0.06,1.5,3,0.5");
  EXPECT_DOUBLE_EQ(m.gain, 0.06);
  EXPECT_DOUBLE_EQ(m.read_sigma, 1.5);
  EXPECT_EQ(m.seed, 3u);
  EXPECT_DOUBLE_EQ(m.shot_dn, 0.5);
  EXPECT_EQ(parseDarkening("0.15,1.5").seed, 1u);
  for (const char* bad : {"0.15", "0.15,x", "2,1", "0.1,-1", "0.1,1,1,1,1"}) {
    try {
      parseDarkening(bad, "--darken");
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--darken"), std::string::npos) << e.what();
    }
  }
}

TEST(FixedPointBlur, KeepsFlatImagesFlatAndDividesNoiseAsPredicted) {
  FixedPointBlur blur;
  cv::Mat out16;
  blur.apply(cv::Mat(60, 80, CV_8UC1, cv::Scalar(37)), 1.3, out16);
  double lo, hi;
  cv::minMaxLoc(out16, &lo, &hi);
  EXPECT_EQ(lo, 37.0 * kBlurScale);
  EXPECT_EQ(hi, 37.0 * kBlurScale);

  cv::Mat noisy(400, 400, CV_8UC1);
  cv::randn(noisy, 128, 10);
  for (double s : {0.7, 1.0, 1.5, 2.0}) {
    blur.apply(noisy, s, out16);
    cv::Mat f;
    out16.convertTo(f, CV_32F, 1.0 / kBlurScale);
    cv::Scalar mean, sd;
    cv::meanStdDev(f(cv::Rect(10, 10, 380, 380)), mean, sd);
    cv::Scalar m0, sd0;
    cv::meanStdDev(noisy, m0, sd0);
    EXPECT_NEAR(sd[0] / sd0[0], blur.noiseGain(s), 0.05 * blur.noiseGain(s)) << "sigma " << s;
    EXPECT_NEAR(blur.noiseGain(s), 1.0 / (2.0 * std::sqrt(M_PI) * s), 0.15 / s) << "sigma " << s;
    // Close to OpenCV's Gaussian blur (reflect-101): the weights are quantized to sixteenths.
    cv::Mat ref;
    cv::GaussianBlur(noisy, ref, cv::Size(0, 0), s, s, cv::BORDER_REFLECT_101);
    cv::Mat ref_f, diff;
    ref.convertTo(ref_f, CV_32F);
    cv::absdiff(f, ref_f, diff);
    EXPECT_LT(cv::mean(diff)[0], 0.6) << "sigma " << s;  // on noise of sigma 10; ref is rounded to 8 bits
    EXPECT_LT(cv::norm(f, ref_f, cv::NORM_INF), 4.0) << "sigma " << s;
  }
  EXPECT_DOUBLE_EQ(denoiseSigmaPx(0.01, 0.05, 0.5, 2.0), 0.0);  // below min: no blur
  EXPECT_NEAR(denoiseSigmaPx(0.3, 0.1, 0.5, 2.0), 0.3 / (0.2 * std::sqrt(M_PI)), 1e-12);
  EXPECT_DOUBLE_EQ(denoiseSigmaPx(3.0, 0.05, 0.5, 2.0), 2.0);  // capped
}

TEST(BandingRemoval, RemovesRowAndColumnOffsetsAndKeepsTheScene) {
  // A smooth scene (vignetting-like ramp and a blob, 16 x grey) plus row offsets
  // (per-frame row noise) and column offsets (column fixed pattern), 0.6 and 0.4 grey.
  const int rows = 240, cols = 320;
  cv::Mat scene(rows, cols, CV_32F);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      scene.at<float>(y, x) =
          float(kBlurScale *
                (20.0 + 0.02 * x + 0.01 * y +
                 8.0 * std::exp(-((x - 150.0) * (x - 150.0) + (y - 110.0) * (y - 110.0)) / (2.0 * 30.0 * 30.0))));
  std::mt19937 rng(3);
  std::normal_distribution<double> row_n(0.0, 0.6 * kBlurScale), col_n(0.0, 0.4 * kBlurScale);
  std::vector<double> ro(rows), co(cols);
  for (double& v : ro) v = row_n(rng);
  for (double& v : co) v = col_n(rng);
  cv::Mat img16(rows, cols, CV_16UC1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      img16.at<uint16_t>(y, x) = cv::saturate_cast<uint16_t>(scene.at<float>(y, x) + ro[size_t(y)] + co[size_t(x)]);
  BandingRemoval banding;
  const BandingStats st = banding.apply(img16, 16, 0.5, 3.0);
  EXPECT_NEAR(st.row_sigma, 0.6, 0.12);
  EXPECT_NEAR(st.column_sigma, 0.4, 0.08);
  // What is left against the scene: well below the banding, and no stripes.
  cv::Mat out;
  img16.convertTo(out, CV_32F);
  cv::Mat diff = (out - scene) / kBlurScale;
  cv::Mat row_mean, col_mean;
  cv::reduce(diff, row_mean, 1, cv::REDUCE_AVG);
  cv::reduce(diff, col_mean, 0, cv::REDUCE_AVG);
  cv::Scalar m, sd_r, sd_c;
  cv::meanStdDev(row_mean, m, sd_r);
  cv::meanStdDev(col_mean, m, sd_c);
  // What is left is the fit's own error: the neighbours' offsets inside its window
  // (the centre weight of a 33-sample quadratic fit is 0.068: ~0.26 of the offsets' std).
  EXPECT_LT(sd_r[0], 0.2);   // from 0.6
  EXPECT_LT(sd_c[0], 0.13);  // from 0.4
  // A clean smooth image is left nearly as it is (the blob is not taken for banding).
  cv::Mat clean;
  scene.convertTo(clean, CV_16U);
  const cv::Mat before = clean.clone();
  const BandingStats st_clean = banding.apply(clean, 16, 0.5, 3.0);
  EXPECT_LT(st_clean.row_sigma, 0.05);
  EXPECT_LT(st_clean.column_sigma, 0.05);
  EXPECT_LE(cv::norm(clean, before, cv::NORM_INF), 1.0);  // at most one sixteenth of a grey level
}

TEST(BandingRemoval, StaysInsideTheFixedPointRangeNextToWhite) {
  // White (255 x 16) beside dark rows: a row darker than its neighbours gets a negative offset, i.e. is raised;
  // its white pixels must stay at most kBlurMax, the end of the homomorphic filter's 16-bit tables.
  const int rows = 120, cols = 160;
  cv::Mat img16(rows, cols, CV_16UC1, cv::Scalar(40 * kBlurScale));
  img16.colRange(0, 40).setTo(255 * kBlurScale);
  for (int y = 1; y < rows; y += 4) img16.row(y).colRange(40, cols).setTo(30 * kBlurScale);
  BandingRemoval banding;
  const BandingStats st = banding.apply(img16, 8, 0.5, 20.0);
  EXPECT_GT(st.row_sigma, 1.0);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(img16, &lo, &hi);
  EXPECT_EQ(hi, double(kBlurMax));  // raised, then clamped
  EXPECT_GE(lo, 0.0);
}

TEST(NoiseAware, DestripingBringsABandedDarkPairCloserToItsUnbandedOutput) {
  // The dark pair of the issue, and the same pair with row and column banding added
  // (0.7 grey each, the REPORT camera's class): with destripe on, the enhanced banded
  // pair is closer to the enhanced unbanded one than with it off.
  const DarkeningModel m = darkSensor();
  const StereoImages clean = darkPair(m, 11);
  StereoImages banded{clean.t_ns, clean.cam0.clone(), clean.cam1.clone()};
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.7);
  for (cv::Mat* img : {&banded.cam0, &banded.cam1}) {
    std::vector<double> ro(size_t(img->rows)), co(size_t(img->cols));
    for (double& v : ro) v = n(rng);
    for (double& v : co) v = n(rng);
    for (int y = 0; y < img->rows; ++y)
      for (int x = 0; x < img->cols; ++x)
        img->at<uint8_t>(y, x) =
            cv::saturate_cast<uint8_t>(img->at<uint8_t>(y, x) + std::lround(ro[size_t(y)] + co[size_t(x)]));
  }
  EnhanceConfig on;
  on.mode = Mode::kNoiseAware;
  EnhanceConfig off = on;
  off.noise_aware.destripe.window_px = 0;
  StereoEnhancer e_on(on), e_off(off);
  auto psnrOf = [](StereoEnhancer& e, const StereoImages& a, const StereoImages& b) {
    const cv::Mat out_a = e.process(a).cam0.clone();
    EXPECT_EQ(e.lastStats().decision, Decision::kEnhanced);
    const cv::Mat out_b = e.process(b).cam0.clone();
    return psnr(out_a, out_b);
  };
  const double p_on = psnrOf(e_on, banded, clean), p_off = psnrOf(e_off, banded, clean);
  e_on.process(banded);
  EXPECT_GT(e_on.lastStats().banding.row_sigma, 0.15);  // after the blur of ~2 px across the rows
  EXPECT_GT(e_on.lastStats().banding.column_sigma, 0.15);
  EXPECT_DOUBLE_EQ(e_off.lastStats().banding.row_sigma, 0.0);
  EXPECT_GT(p_on, p_off + 2.0) << "PSNR banded vs clean output: destripe on " << p_on << " dB, off " << p_off << " dB";
}

TEST(NoiseAware, BoundsTheOutputNoiseOfANoisyDarkPairWhereCombinedDoesNot) {
  const DarkeningModel m = darkSensor();
  StereoEnhancer probe(withMode(Mode::kNoiseAware));
  probe.process(darkPair(m, 1));
  const EnhanceStats& st = probe.lastStats();
  ASSERT_EQ(st.decision, Decision::kEnhanced) << toString(st.decision);
  EXPECT_NEAR(st.mean_grey, 8.5, 1.5);
  EXPECT_NEAR(st.noise_sigma_in, 2.4, 0.4);
  EXPECT_GT(st.denoise_sigma_px, 0.5);

  const double combined = outputNoiseStd(Mode::kCombined, m);
  const double noise_aware = outputNoiseStd(Mode::kNoiseAware, m);
  std::printf("output noise std: combined %.1f, noise_aware %.1f (bound %.1f, clip %.2f, blur %.2f px)\n", combined,
              noise_aware, st.output_noise_bound, st.clip_limit, st.denoise_sigma_px);
  EXPECT_GT(combined, 35.0);
  EXPECT_LT(noise_aware, 20.0);
  EXPECT_LT(noise_aware, 0.5 * combined);
}

TEST(NoiseAware, StaysCloseToCombinedOnACleanDarkPair) {
  DarkeningModel clean;  // a 6.7x exposure cut, no noise but the rounding to 8 bits
  clean.gain = 0.15;
  StereoImages in;
  in.cam0 = darkenImage(excerpt(0, 0), clean, 1);
  in.cam1 = darkenImage(excerpt(1, 0), clean, 2);
  StereoEnhancer na(withMode(Mode::kNoiseAware)), comb(withMode(Mode::kCombined));
  const StereoImages a = na.process(in), b = comb.process(in);
  ASSERT_EQ(na.lastStats().decision, Decision::kEnhanced);
  EXPECT_DOUBLE_EQ(na.lastStats().denoise_sigma_px, 0.0);
  const double p0 = psnr(a.cam0, b.cam0), p1 = psnr(a.cam1, b.cam1);
  std::printf("clean dark pair: noise_aware vs combined PSNR %.1f / %.1f dB, clip %.2f\n", p0, p1,
              na.lastStats().clip_limit);
  EXPECT_GT(p0, 30.0);
  EXPECT_GT(p1, 30.0);
}

TEST(NoiseAware, DecidesPerPair) {
  StereoEnhancer e(withMode(Mode::kNoiseAware));
  // Bright real pair: not dark, passed through (the very same buffers).
  StereoImages bright;
  bright.cam0 = excerpt(0, 0);
  bright.cam1 = excerpt(1, 0);
  StereoImages out = e.process(bright);
  EXPECT_EQ(e.lastStats().decision, Decision::kNotDark);
  EXPECT_FALSE(e.lastStats().enhanced);
  EXPECT_EQ(out.cam0.data, bright.cam0.data);
  EXPECT_EQ(e.lastStats().noise_sigma_out, e.lastStats().noise_sigma_in);

  // Dark and flat, noise only (a lens cap): nothing to enhance.
  const StereoImages cap = lensCapPair();
  out = e.process(cap);
  EXPECT_EQ(e.lastStats().decision, Decision::kNoSignal);
  EXPECT_LT(e.lastStats().snr, 0.5);
  EXPECT_EQ(out.cam0.data, cap.cam0.data);

  // Dark real scene with sensor noise: enhanced, and the statistics say how.
  out = e.process(darkPair(darkSensor(), 1));
  const EnhanceStats& st = e.lastStats();
  EXPECT_EQ(st.decision, Decision::kEnhanced);
  EXPECT_TRUE(st.enhanced);
  EXPECT_EQ(st.applied, Mode::kNoiseAware);
  EXPECT_GE(st.clip_limit, e.config().noise_aware.clip.min_clip);
  EXPECT_LE(st.clip_limit, e.config().clahe.clip_limit);
  EXPECT_GT(st.homomorphic_noise, 0.0);
  EXPECT_NEAR(st.output_noise_bound, st.clip_limit * st.homomorphic_noise, 1e-9);

  // An output-noise limit below what this pair needs: passed through, flagged.
  EnhanceConfig strict = withMode(Mode::kNoiseAware);
  strict.noise_aware.decision.max_output_noise = 0.5;
  StereoEnhancer s(strict);
  const StereoImages dark = darkPair(darkSensor(), 1);
  out = s.process(dark);
  EXPECT_EQ(s.lastStats().decision, Decision::kTooNoisy);
  EXPECT_EQ(out.cam0.data, dark.cam0.data);
}

TEST(NoiseAware, CrossFadesBetweenRawAndEnhancedOverTransitionFrames) {
  EnhanceConfig cfg = withMode(Mode::kNoiseAware);
  StereoEnhancer cut(cfg);  // transition_frames 0: the enhanced pair itself
  cfg.noise_aware.decision.transition_frames = 4;
  StereoEnhancer fade(cfg);
  const StereoImages dark = darkPair(darkSensor(), 1);
  const cv::Mat enhanced = cut.process(dark).cam0.clone();
  ASSERT_EQ(cut.lastStats().decision, Decision::kEnhanced);
  auto maxDiff = [](const cv::Mat& a, const cv::Mat& b) {
    double m = 0.0;
    cv::minMaxLoc(cv::abs(a - b) + cv::abs(b - a), nullptr, &m);
    return m;
  };
  // Fading in: 1/4, 2/4, 3/4 of the enhanced pair, then the enhanced pair.
  for (int k = 1; k <= 4; ++k) {
    const cv::Mat out = fade.process(dark).cam0;
    const double w = k / 4.0;
    EXPECT_DOUBLE_EQ(fade.lastStats().blend, w);
    EXPECT_TRUE(fade.lastStats().enhanced);
    EXPECT_EQ(fade.lastStats().decision, Decision::kEnhanced);
    cv::Mat expected;
    cv::addWeighted(dark.cam0, 1.0 - w, enhanced, w, 0.0, expected);
    EXPECT_LE(maxDiff(out, expected), 1.0) << "frame " << k;
  }
  // The light returns: fading out over 4 pairs (the enhanced image of the bright pair, less and less of it).
  StereoImages bright;
  bright.cam0 = excerpt(0, 0);
  bright.cam1 = excerpt(1, 0);
  for (int k = 3; k >= 1; --k) {
    const cv::Mat out = fade.process(bright).cam0;
    EXPECT_EQ(fade.lastStats().decision, Decision::kNotDark);
    EXPECT_DOUBLE_EQ(fade.lastStats().blend, k / 4.0);
    EXPECT_TRUE(fade.lastStats().enhanced);
    EXPECT_GT(maxDiff(out, bright.cam0), 2.0);
  }
  StereoImages out = fade.process(bright);
  EXPECT_EQ(fade.lastStats().blend, 0.0);
  EXPECT_FALSE(fade.lastStats().enhanced);
  EXPECT_EQ(out.cam0.data, bright.cam0.data);  // passed through again
  // Half faded in, then a pair without signal (a lens cap): raw at once, no fade.
  fade.process(dark);
  fade.process(dark);
  ASSERT_DOUBLE_EQ(fade.lastStats().blend, 0.5);
  const StereoImages cap = lensCapPair();
  out = fade.process(cap);
  EXPECT_EQ(fade.lastStats().decision, Decision::kNoSignal);
  EXPECT_EQ(fade.lastStats().blend, 0.0);
  EXPECT_EQ(out.cam0.data, cap.cam0.data);
}

TEST(NoiseAware, IdenticalContentGivesIdenticalOutput) {
  StereoImages in;
  in.cam0 = darkenImage(excerpt(0, 0), darkSensor(), 1);
  in.cam1 = in.cam0.clone();
  StereoEnhancer e(withMode(Mode::kNoiseAware));
  const StereoImages out = e.process(in);
  ASSERT_EQ(e.lastStats().decision, Decision::kEnhanced);
  EXPECT_EQ(cv::norm(out.cam0, out.cam1, cv::NORM_INF), 0.0);
}

TEST(FastHomomorphic, SixteenBitInputOfTheSameImageMatchesTheEightBitPath) {
  const cv::Mat img = excerpt(0, 0);
  cv::Mat img16;
  img.convertTo(img16, CV_16U, kBlurScale);
  FastHomomorphic f(HomomorphicParams{});
  std::vector<uint32_t> h8, h16;
  f.lowPass(0, img);
  f.sampleHistogram(0, img, h8);
  f.sampleHistogram(0, img16, h16);
  size_t differ = 0;
  for (size_t i = 0; i < h8.size(); ++i) differ += h8[i] != h16[i];
  EXPECT_LT(differ, 40u);  // float rounding of the two tables moves a few samples by one code
}

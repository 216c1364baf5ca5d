#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "enhance/homomorphic_filter.h"
#include "enhance/image_quality.h"
#include "enhance/stereo_enhancer.h"
#include "test_enhance_data.h"

using namespace lmsckf;
using namespace lmsckf::enhance;

TEST(HomomorphicGain, DcIsLowGainAndHighFrequenciesReachHighGain) {
  HomomorphicParams p;
  EXPECT_DOUBLE_EQ(homomorphicGain(p, 0, 0), p.r_l);
  EXPECT_NEAR(homomorphicGain(p, 700, 400), p.r_h, 1e-12);
  // At D = D0: (rH - rL)(1 - e^-c) + rL.
  EXPECT_NEAR(homomorphicGain(p, p.d0, 0), (p.r_h - p.r_l) * (1 - std::exp(-p.c)) + p.r_l, 1e-12);
  EXPECT_DOUBLE_EQ(homomorphicGain(p, 3, 4), homomorphicGain(p, 5, 0));  // radial in index units
}

TEST(HomomorphicReference, ConstantImageMapsToConstant) {
  HomomorphicParams p;
  const cv::Mat img(48, 64, CV_8UC1, cv::Scalar(100));
  const cv::Mat h = homomorphicReferenceLog(img, p);
  double lo, hi;
  cv::minMaxLoc(h, &lo, &hi);
  EXPECT_NEAR(lo, p.r_l * std::log(101.0), 1e-9);  // H(0,0) = rL on the DC term only
  EXPECT_NEAR(hi, p.r_l * std::log(101.0), 1e-9);
  // The fast path agrees.
  FastHomomorphic fast(p);
  cv::Mat hf;
  fast.logImage(img, hf);
  cv::minMaxLoc(hf, &lo, &hi);
  EXPECT_NEAR(lo, p.r_l * std::log(101.0), 1e-5);
  EXPECT_NEAR(hi, p.r_l * std::log(101.0), 1e-5);
  // And the whole pipeline gives a constant image.
  EnhanceConfig cfg;
  cfg.mode = Mode::kCombined;
  StereoEnhancer e(cfg);
  const cv::Mat out = e.processImage(img);
  cv::minMaxLoc(out, &lo, &hi);
  EXPECT_EQ(lo, hi);
}

TEST(HomomorphicReference, MultipliesEveryDctCoefficientByH) {
  // A textured 8-bit image: DCT(h) / DCT(ln(1+I)) must be H(u,v) at every
  // coefficient that is not ~0 (checks the D definition, DC = rL, HF -> rH).
  cv::Mat img(40, 56, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  HomomorphicParams p;
  p.d0 = 6;
  const cv::Mat h = homomorphicReferenceLog(img, p);
  cv::Mat l;
  img.convertTo(l, CV_64F);
  cv::log(l + 1.0, l);
  cv::Mat fl, fh;
  cv::dct(l, fl);
  cv::dct(h, fh);
  int checked = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      if (std::abs(fl.at<double>(v, u)) < 1e-3) continue;
      EXPECT_NEAR(fh.at<double>(v, u) / fl.at<double>(v, u), homomorphicGain(p, u, v), 1e-9) << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, 2000);
  EXPECT_NEAR(fh.at<double>(0, 0) / fl.at<double>(0, 0), p.r_l, 1e-12);
  EXPECT_NEAR(fh.at<double>(39, 55) / fl.at<double>(39, 55), p.r_h, 1e-6);
}

TEST(HomomorphicReference, OddSizesArePaddedAndCroppedBack) {
  cv::Mat img(33, 47, CV_8UC1);
  cv::RNG rng(3);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat h = homomorphicReferenceLog(img, HomomorphicParams{});
  EXPECT_EQ(h.size(), img.size());
  EXPECT_TRUE(cv::checkRange(h));
}

TEST(FastHomomorphic, LowPassMatchesTheFullDctOnARealFrame) {
  const auto files = test::excerptImages(0);
  ASSERT_FALSE(files.empty());
  const cv::Mat img = cv::imread(files[0], cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(img.size(), cv::Size(752, 480));
  HomomorphicParams p;
  const cv::Mat ref = homomorphicReferenceLog(img, p);
  FastHomomorphic fast(p);
  cv::Mat h;
  fast.logImage(img, h);
  cv::Mat h64;
  h.convertTo(h64, CV_64F);
  const double rms = std::sqrt(meanSquaredError(h64, ref));
  EXPECT_LT(rms, 0.01) << "log-domain RMS difference";  // measured ~0.002
  EXPECT_EQ(fastDownsampleFactor(p, 752, 480), 8);
}

// The target of issue 4: the fast combined path within 35 dB PSNR of the
// literal reference path on real frames (bright and darkened).
TEST(FastHomomorphic, CombinedFastPathIsWithin35DbOfReferenceOnRealFrames) {
  const auto files = test::excerptImages(0);
  ASSERT_GE(files.size(), 2u);
  EnhanceConfig cfg;
  cfg.mode = Mode::kCombined;
  StereoEnhancer fast(cfg);
  EnhanceConfig homo_cfg = cfg;
  homo_cfg.mode = Mode::kHomomorphic;
  StereoEnhancer fast_homo(homo_cfg);
  for (size_t i = 0; i < 2; ++i) {
    const cv::Mat bright = cv::imread(files[i * 3], cv::IMREAD_GRAYSCALE);
    const cv::Mat dark = test::darkenImage(bright, 0.15, 1.5, static_cast<unsigned>(i));
    for (const cv::Mat& img : {bright, dark}) {
      const double p_comb = psnr(fast.processImage(img), referenceEnhance(img, cfg, true));
      const double p_homo = psnr(fast_homo.processImage(img), referenceEnhance(img, cfg, false));
      EXPECT_GE(p_comb, 35.0);
      EXPECT_GE(p_homo, 35.0);
      std::printf("frame %zu mean %.1f: PSNR fast vs reference: combined %.2f dB, homomorphic only %.2f dB\n", i,
                  cv::mean(img)[0], p_comb, p_homo);
    }
  }
}

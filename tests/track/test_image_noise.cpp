#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "common/image_noise.h"
#include "synthetic_rig.h"

using lmsckf::noiseSigmaGrey;

namespace {
cv::Mat withNoise(const cv::Mat& img, double sigma, uint64_t seed) {
  cv::Mat noise(img.size(), CV_32FC1), f;
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
  img.convertTo(f, CV_32FC1);
  cv::Mat out;
  cv::Mat(f + noise).convertTo(out, CV_8UC1);  // rounds and saturates
  return out;
}
}  // namespace

TEST(ImageNoise, RecoversTheSigmaOfGaussianNoiseOnTexture) {
  // A textured 752x480 image (the tracker's case), not a flat one: the
  // median of the Laplacian-difference response must ignore the texture.
  const cv::Mat tex = lmsckf::test::proceduralTexture(752, 480, 11);
  const double clean = noiseSigmaGrey(tex);
  EXPECT_LT(clean, 1.5);
  for (const double sigma : {3.0, 8.0, 20.0}) {
    cv::Mat dim;
    tex.convertTo(dim, -1, 0.5, 60.0);  // keep clear of 0 and 255 (clipping hides noise)
    const double est = noiseSigmaGrey(withNoise(dim, sigma, 7));
    EXPECT_NEAR(est, sigma, 0.15 * sigma + 0.6) << "sigma " << sigma;
  }
}

TEST(ImageNoise, FlatAndTinyImages) {
  EXPECT_LT(noiseSigmaGrey(cv::Mat(100, 100, CV_8UC1, cv::Scalar(80))), 0.2);  // quantisation floor only
  EXPECT_EQ(noiseSigmaGrey(cv::Mat(2, 2, CV_8UC1, cv::Scalar(80))), 0.0);
  EXPECT_NEAR(noiseSigmaGrey(withNoise(cv::Mat(200, 200, CV_8UC1, cv::Scalar(100)), 5.0, 1), 1), 5.0, 0.5);
}

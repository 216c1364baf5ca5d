#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "enhance/stereo_clahe.h"
#include "test_enhance_data.h"

using namespace lmsckf;
using namespace lmsckf::enhance;

namespace {
void expectMatchesOpenCv(const cv::Mat& img, const ClaheParams& p) {
  StereoClahe mine(p);
  cv::Mat out;
  mine.apply(&img, &out, 1);
  cv::Mat cv_out;
  cv::createCLAHE(p.clip_limit, cv::Size(p.tiles_x, p.tiles_y))->apply(img, cv_out);
  EXPECT_LE(cv::norm(out, cv_out, cv::NORM_INF), 1.0);  // fixed-point rounding only
  cv::Mat diff;
  cv::absdiff(out, cv_out, diff);
  EXPECT_LT(cv::mean(diff)[0], 0.02);
}
}  // namespace

TEST(StereoClahe, SingleImageEqualsOpenCvClahe) {
  const auto files = test::excerptImages(0);
  ASSERT_FALSE(files.empty());
  const cv::Mat img = cv::imread(files[0], cv::IMREAD_GRAYSCALE);
  expectMatchesOpenCv(img, ClaheParams{});
  ClaheParams p;
  p.clip_limit = 2;
  p.tiles_x = 4;
  p.tiles_y = 6;
  expectMatchesOpenCv(img, p);
  // A size the grid does not divide (OpenCV pads with reflect-101).
  expectMatchesOpenCv(img(cv::Rect(3, 5, 701, 455)).clone(), ClaheParams{});
}

TEST(StereoClahe, IdenticalPairGivesIdenticalImages) {
  const cv::Mat img = cv::imread(test::excerptImages(0)[1], cv::IMREAD_GRAYSCALE);
  StereoClahe c(ClaheParams{});
  const cv::Mat in[2] = {img, img.clone()};
  cv::Mat out[2];
  c.apply(in, out, 2);
  EXPECT_EQ(cv::norm(out[0], out[1], cv::NORM_INF), 0.0);
}

TEST(StereoClahe, PooledCurvesAreSharedAcrossTheTwoImages) {
  // Left half dark, right half bright in image A; the opposite in B. With
  // pooled tile histograms a given grey value at a given place maps to the
  // same output in both images.
  cv::Mat a(64, 64, CV_8UC1), b(64, 64, CV_8UC1);
  cv::RNG rng(5);
  rng.fill(a, cv::RNG::UNIFORM, 0, 120);
  rng.fill(b, cv::RNG::UNIFORM, 100, 256);
  a.at<uint8_t>(10, 10) = 110;
  b.at<uint8_t>(10, 10) = 110;
  ClaheParams p;
  p.tiles_x = p.tiles_y = 2;
  StereoClahe c(p);
  const cv::Mat in[2] = {a, b};
  cv::Mat out[2];
  c.apply(in, out, 2);
  EXPECT_EQ(out[0].at<uint8_t>(10, 10), out[1].at<uint8_t>(10, 10));
}

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "common/error.h"
#include "common/test_paths.h"
#include "enhance/image_quality.h"

using namespace lmsckf;
using namespace lmsckf::enhance;

TEST(ImageQuality, MsePsnrOnKnownValues) {
  const cv::Mat a(10, 10, CV_8UC1, cv::Scalar(100));
  const cv::Mat b(10, 10, CV_8UC1, cv::Scalar(110));
  EXPECT_DOUBLE_EQ(meanSquaredError(a, b), 100.0);
  EXPECT_NEAR(psnr(a, b), 10 * std::log10(255.0 * 255.0 / 100.0), 1e-12);
  EXPECT_TRUE(std::isinf(psnr(a, a)));
  EXPECT_THROW(meanSquaredError(a, cv::Mat(5, 5, CV_8UC1)), InputError);
}

TEST(ImageQuality, SsimOfIdenticalImagesIsOneAndDropsWithNoise) {
  cv::Mat a(64, 80, CV_8UC1);
  cv::RNG rng(1);
  rng.fill(a, cv::RNG::UNIFORM, 0, 256);
  EXPECT_NEAR(ssim(a, a), 1.0, 1e-12);
  cv::Mat n(a.size(), CV_8UC1);
  rng.fill(n, cv::RNG::NORMAL, 0, 20);
  cv::Mat b;
  cv::add(a, n, b);
  EXPECT_LT(ssim(a, b), 0.99);
  EXPECT_THROW(ssim(a, cv::Mat(64, 80, CV_8UC3)), InputError);
  EXPECT_THROW(ssim(cv::Mat(8, 8, CV_8UC1, cv::Scalar(1)), cv::Mat(8, 8, CV_8UC1, cv::Scalar(1))), InputError);
}

TEST(ImageQuality, SsimDownsamplesLikeSsimM) {
  // f = round(min(H,W)/256) = 2 for 512x384: the statistic equals SSIM of
  // the 2x2 block means.
  cv::Mat a(384, 512, CV_8UC1), b(384, 512, CV_8UC1);
  cv::RNG rng(9);
  rng.fill(a, cv::RNG::UNIFORM, 0, 256);
  rng.fill(b, cv::RNG::UNIFORM, 0, 256);
  cv::Mat ad, bd;
  cv::Mat a64, b64;
  a.convertTo(a64, CV_64F);
  b.convertTo(b64, CV_64F);
  cv::resize(a64, ad, cv::Size(256, 192), 0, 0, cv::INTER_AREA);
  cv::resize(b64, bd, cv::Size(256, 192), 0, 0, cv::INTER_AREA);
  SsimOptions no_down;
  no_down.auto_downsample = false;
  EXPECT_NEAR(ssim(a, b), ssim(ad, bd, no_down), 1e-9);
}

// Golden values from the original MATLAB code on five TID2013 pairs. Their
// notes (ResultsCalibra.md) say SSIM was run on rgb2gray input with ssim.m's
// downsampling removed; PSNR is skimage's over the three RGB channels.
TEST(ImageQuality, ReproducesTid2013GoldenValues) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const std::string dir = shared + "/iqa_golden_tid2013/";
  std::ifstream csv(dir + "results_official.csv");
  ASSERT_TRUE(csv) << dir;
  std::string line, header;
  std::getline(csv, header);
  std::vector<std::string> names;
  {
    std::stringstream ss(header);
    std::string cell;
    std::getline(ss, cell, ',');
    while (std::getline(ss, cell, ',')) names.push_back(cell);
  }
  std::map<std::string, std::vector<double>> rows;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string key, cell;
    std::getline(ss, key, ',');
    while (std::getline(ss, cell, ',')) rows[key].push_back(std::stod(cell));
  }
  ASSERT_EQ(rows["ssim"].size(), names.size());
  SsimOptions golden_opts;
  golden_opts.auto_downsample = false;
  for (size_t i = 0; i < names.size(); ++i) {
    const cv::Mat ref = cv::imread(dir + "ref_dir/" + names[i], cv::IMREAD_COLOR);
    const cv::Mat dist = cv::imread(dir + "dist_dir/" + names[i], cv::IMREAD_COLOR);
    ASSERT_FALSE(ref.empty());
    const double s = ssim(rgbToGrayMatlab(ref), rgbToGrayMatlab(dist), golden_opts);
    EXPECT_NEAR(s, rows["ssim"][i], 0.005) << names[i];
    EXPECT_NEAR(s, rows["ssim"][i], 0.0006) << names[i];  // in fact equal to the 4 printed digits
    EXPECT_NEAR(psnr(ref, dist), rows["psnr"][i], 0.006) << names[i];
  }
}

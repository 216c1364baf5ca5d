// The Table 1/2 evaluation moved out of lmsckf_enhance (evaluation_table.h).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "enhance/darkening.h"
#include "enhance/evaluation_table.h"
#include "test_enhance_data.h"

using namespace lmsckf;
using namespace lmsckf::enhance;

namespace {

MethodResult result(const std::string& name, int corners, int real, double ssim) {
  MethodResult m;
  m.method = name;
  m.corners = corners;
  m.real_corners = real;
  m.ssim = ssim;
  m.psnr = 10 * ssim;
  m.noise_sigma = corners / 100.0;
  return m;
}

}  // namespace

TEST(EvaluationTable, PrepareCropsAndMasks) {
  cv::Mat dark(100, 120, CV_8UC1, cv::Scalar(10)), ref(100, 120, CV_8UC1, cv::Scalar(200));
  dark(cv::Rect(0, 0, 60, 100)).setTo(30);
  cv::Mat ignore = cv::Mat::zeros(dark.size(), CV_8UC1);
  ignore.at<uint8_t>(50, 100) = 255;
  const EvaluationFrame f = prepareEvaluationFrame("f.png", dark, ref, 8, ignore);
  EXPECT_EQ(f.dark.size(), cv::Size(104, 84));
  EXPECT_EQ(f.reference.size(), cv::Size(104, 84));
  EXPECT_NEAR(f.mean_grey, (52 * 30.0 + 52 * 10.0) / 104, 1e-9);
  // The ignored pixel, dilated by 4 px, is cut out: 9 x 9 = 81 pixels.
  EXPECT_EQ(cv::countNonZero(f.mask), 104 * 84 - 81);
  EXPECT_EQ(f.mask.at<uint8_t>(50 - 8, 100 - 8 + 4), 0);
  EXPECT_EQ(f.mask.at<uint8_t>(50 - 8, 100 - 8 + 5), 255);
  EXPECT_THROW(prepareEvaluationFrame("f.png", dark, ref(cv::Rect(0, 0, 50, 50)), 0), InputError);
  EXPECT_THROW(prepareEvaluationFrame("f.png", dark, ref, 45), InputError);
}

TEST(EvaluationTable, SummarizesAndCountsTheIssueChecks) {
  std::vector<FrameEvaluation> frames(2);
  frames[0].methods = {result("original", 100, 50, 0.2), result("clahe", 400, 100, 0.5),
                       result("noise_aware", 300, 120, 0.6)};
  frames[1].methods = {result("original", 0, 0, 0.1), result("clahe", 200, 100, 0.4),
                       result("noise_aware", 100, 40, 0.3)};
  const std::vector<MethodSummary> s = summarize(frames);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[2].method, "noise_aware");
  EXPECT_EQ(s[2].frames, 2);
  EXPECT_NEAR(s[2].mean_corner_ratio, (3.0 + 100.0) / 2, 1e-12);  // the original's 0 corners count as 1
  EXPECT_NEAR(s[2].mean_real_share, (0.4 + 0.4) / 2, 1e-12);
  EXPECT_NEAR(s[2].mean_ssim, 0.45, 1e-12);
  EXPECT_NEAR(s[2].mean_noise_sigma, 2.0, 1e-12);
  EXPECT_EQ(s[2].ssim_above_original, 2);
  EXPECT_EQ(s[2].ssim_at_least_clahe, 1);
  EXPECT_EQ(s[2].share_at_least_clahe, 1);  // 0.4 >= 0.25, 0.4 < 0.5
  EXPECT_EQ(s[0].ssim_above_original, 0);
  frames[1].methods.pop_back();
  EXPECT_THROW(summarize(frames), InputError);
}

TEST(EvaluationTable, HistogramSummary) {
  cv::Mat img(10, 10, CV_8UC1, cv::Scalar(0));
  img.rowRange(5, 10).setTo(255);
  const HistogramSummary h = histogramSummary(img);
  EXPECT_DOUBLE_EQ(h.mean, 127.5);
  EXPECT_EQ(h.p10, 0);
  EXPECT_EQ(h.p90, 255);
  EXPECT_DOUBLE_EQ(h.share_at_0, 0.5);
  EXPECT_DOUBLE_EQ(h.share_at_255, 0.5);
  EXPECT_EQ(h.levels, 2);
}

TEST(EvaluationTable, EvaluatesEveryMethodOnADarkenedRealFrame) {
  const cv::Mat bright = cv::imread(test::excerptImages(0).at(0), cv::IMREAD_GRAYSCALE);
  DarkeningModel m;
  m.gain = 0.065;
  m.read_sigma = 1.5;
  m.shot_dn = 0.5;
  const EvaluationFrame f = prepareEvaluationFrame("v101", darkenImage(bright, m, 1), bright, 0);
  EvaluationOptions opt;
  opt.with_reference_path = false;
  const FrameEvaluation e = evaluateFrame(f, EnhanceConfig{}, opt);
  std::vector<std::string> names;
  for (const MethodResult& r : e.methods) names.push_back(r.method);
  EXPECT_EQ(names, (std::vector<std::string>{"original", "clahe", "homomorphic", "combined", "noise_aware"}));
  const MethodResult& comb = e.methods[3];
  const MethodResult& na = e.methods[4];
  std::printf("combined: %d corners, share %.3f, SSIM %.3f, noise %.1f; noise_aware: %d, %.3f, %.3f, %.1f\n",
              comb.corners, comb.realShare(), comb.ssim, comb.noise_sigma, na.corners, na.realShare(), na.ssim,
              na.noise_sigma);
  EXPECT_GT(na.ssim, e.methods[0].ssim);
  EXPECT_GT(na.ssim, comb.ssim);
  EXPECT_GT(na.realShare(), comb.realShare());
  EXPECT_LT(na.noise_sigma, 0.5 * comb.noise_sigma);
}

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "common/error.h"
#include "enhance/stereo_enhancer.h"
#include "test_enhance_data.h"

using namespace lmsckf;
using namespace lmsckf::enhance;

namespace {

StereoImages realPair(size_t i) {
  StereoImages p;
  p.t_ns = 1403715273262142976LL + static_cast<int64_t>(i);
  p.cam0 = cv::imread(test::excerptImages(0).at(i), cv::IMREAD_GRAYSCALE);
  p.cam1 = cv::imread(test::excerptImages(1).at(i), cv::IMREAD_GRAYSCALE);
  return p;
}

EnhanceConfig withMode(Mode m) {
  EnhanceConfig c;
  c.mode = m;
  return c;
}

std::string inputErrorOf(StereoEnhancer& e, const StereoImages& in) {
  try {
    e.process(in);
  } catch (const InputError& err) {
    return err.what();
  }
  return "";
}

// Mean absolute grey difference of 5x5 patch means at corresponding points,
// divided by the mean of the two images' standard deviations (so contrast
// stretching alone does not change it).
double normalizedStereoDifference(const cv::Mat& a, const cv::Mat& b, const std::vector<cv::Point2f>& pa,
                                  const std::vector<cv::Point2f>& pb) {
  cv::Mat ma, mb;
  cv::blur(a, ma, cv::Size(5, 5));
  cv::blur(b, mb, cv::Size(5, 5));
  double sum = 0;
  for (size_t i = 0; i < pa.size(); ++i)
    sum += std::abs(static_cast<double>(ma.at<uint8_t>(cvRound(pa[i].y), cvRound(pa[i].x))) -
                    mb.at<uint8_t>(cvRound(pb[i].y), cvRound(pb[i].x)));
  cv::Scalar m0, s0, m1, s1;
  cv::meanStdDev(a, m0, s0);
  cv::meanStdDev(b, m1, s1);
  return sum / pa.size() / (0.5 * (s0[0] + s1[0]));
}

}  // namespace

TEST(StereoEnhancer, KeepsStampAndSizeInEveryMode) {
  const StereoImages in = realPair(0);
  for (Mode m : {Mode::kBypass, Mode::kClahe, Mode::kHomomorphic, Mode::kCombined, Mode::kAuto}) {
    StereoEnhancer e(withMode(m));
    const StereoImages out = e.process(in);
    EXPECT_EQ(out.t_ns, in.t_ns);
    ASSERT_EQ(out.cam0.size(), in.cam0.size());
    ASSERT_EQ(out.cam1.size(), in.cam1.size());
    EXPECT_EQ(out.cam0.type(), CV_8UC1);
    EXPECT_GE(e.lastStats().time_ms, 0.0);
  }
}

TEST(StereoEnhancer, IdenticalContentGivesIdenticalOutput) {
  StereoImages in = realPair(2);
  in.cam1 = in.cam0.clone();
  for (Mode m : {Mode::kClahe, Mode::kHomomorphic, Mode::kCombined}) {
    StereoEnhancer e(withMode(m));
    const StereoImages out = e.process(in);
    EXPECT_EQ(cv::norm(out.cam0, out.cam1, cv::NORM_INF), 0.0) << toString(m);
  }
}

TEST(StereoEnhancer, BypassPassesTheImagesThrough) {
  const StereoImages in = realPair(0);
  StereoEnhancer e(withMode(Mode::kBypass));
  const StereoImages out = e.process(in);
  EXPECT_EQ(out.cam0.data, in.cam0.data);
  EXPECT_EQ(out.cam1.data, in.cam1.data);
  EXPECT_EQ(e.lastStats().applied, Mode::kBypass);
}

TEST(StereoEnhancer, OutputDoesNotAliasInternalBuffers) {
  StereoEnhancer e(withMode(Mode::kCombined));
  const StereoImages first = e.process(realPair(0));
  const cv::Mat kept = first.cam0.clone();
  StereoImages dark = realPair(1);
  dark.cam0 = test::darkenImage(dark.cam0, 0.1, 1.0, 1);
  dark.cam1 = test::darkenImage(dark.cam1, 0.1, 1.0, 2);
  e.process(dark);
  EXPECT_EQ(cv::norm(first.cam0, kept, cv::NORM_INF), 0.0);
}

TEST(StereoEnhancer, ReusesReleasedOutputBuffersButNeverHeldOnes) {
  StereoEnhancer e(withMode(Mode::kClahe));
  const StereoImages in = realPair(0);
  const uint8_t* first = e.process(in).cam0.data;  // released at once
  const StereoImages held = e.process(in);
  EXPECT_EQ(held.cam0.data, first);            // the released buffer came back
  const StereoImages again = e.process(held);  // input = the held previous output
  EXPECT_NE(again.cam0.data, held.cam0.data);
  EXPECT_EQ(cv::norm(again.cam0, e.process(held).cam0, cv::NORM_INF), 0.0);
}

TEST(StereoEnhancer, AutoModeEnhancesOnlyDarkFramesWithHysteresis) {
  EnhanceConfig cfg = withMode(Mode::kAuto);
  cfg.auto_mode.dark_enter_mean = 50;
  cfg.auto_mode.dark_leave_mean = 70;
  StereoEnhancer e(cfg);
  const StereoImages bright = realPair(0);  // mean grey ~140
  auto scaled = [&](double gain) {
    StereoImages s;
    bright.cam0.convertTo(s.cam0, CV_8U, gain);
    bright.cam1.convertTo(s.cam1, CV_8U, gain);
    return s;
  };
  const std::vector<std::pair<double, Mode>> steps = {
      {1.0, Mode::kBypass},     // bright
      {0.42, Mode::kBypass},    // ~58: between the thresholds, still bright
      {0.25, Mode::kCombined},  // ~35: dark, switch on
      {0.42, Mode::kCombined},  // ~58: between the thresholds, stays on
      {0.6, Mode::kBypass},     // ~83: above leave threshold, off
  };
  for (const auto& [gain, expected] : steps) {
    const StereoImages out = e.process(scaled(gain));
    EXPECT_EQ(e.lastStats().applied, expected) << "gain " << gain << " mean " << e.lastStats().mean_grey;
    EXPECT_EQ(e.lastStats().requested, Mode::kAuto);
  }
  e.reset();
  EXPECT_EQ((e.process(scaled(0.42)), e.lastStats().applied), Mode::kBypass);
}

TEST(StereoEnhancer, MalformedInputThrowsInputErrorNamingTheImage) {
  StereoEnhancer e(withMode(Mode::kCombined));
  StereoImages empty;
  EXPECT_NE(inputErrorOf(e, empty).find("cam0"), std::string::npos);
  StereoImages wrong16;
  wrong16.cam0 = cv::Mat(480, 752, CV_16UC1, cv::Scalar(1000));
  EXPECT_NE(inputErrorOf(e, wrong16).find("cam0"), std::string::npos);
  EXPECT_NE(inputErrorOf(e, wrong16).find("CV_16U"), std::string::npos);
  StereoImages colour = realPair(0);
  cv::cvtColor(colour.cam1, colour.cam1, cv::COLOR_GRAY2BGR);
  EXPECT_NE(inputErrorOf(e, colour).find("cam1"), std::string::npos);
  StereoImages sizes = realPair(0);
  sizes.cam1 = sizes.cam1(cv::Rect(0, 0, 640, 480)).clone();
  EXPECT_NE(inputErrorOf(e, sizes).find("cam1"), std::string::npos);
  StereoImages tiny;
  tiny.cam0 = cv::Mat(4, 4, CV_8UC1, cv::Scalar(3));
  EXPECT_NE(inputErrorOf(e, tiny).find("too small"), std::string::npos);
  // And the enhancer keeps working afterwards.
  EXPECT_NO_THROW(e.process(realPair(0)));
}

TEST(StereoEnhancer, LeftOnlyPairIsEnhancedAlone) {
  StereoImages in = realPair(0);
  in.cam1 = cv::Mat();
  StereoEnhancer e(withMode(Mode::kCombined));
  const StereoImages out = e.process(in);
  EXPECT_FALSE(out.hasCam1());
  EXPECT_EQ(out.cam0.size(), in.cam0.size());
}

// Real EuRoC stereo: brightness difference at corresponding pixels (KLT
// matches cam0 -> cam1) before and after enhancement, pooled (shared) vs
// each camera enhanced on its own. Printed for docs/enhance.md.
TEST(StereoEnhancer, StereoBrightnessConsistencyOnRealEuroc) {
  for (double gain : {1.0, 0.15}) {
    StereoImages in = realPair(3);
    if (gain != 1.0) {
      in.cam0 = test::darkenImage(in.cam0, gain, 1.5, 11);
      in.cam1 = test::darkenImage(in.cam1, gain, 1.5, 12);
    }
    std::vector<cv::Point2f> p0, p1;
    const StereoImages orig = realPair(3);
    cv::goodFeaturesToTrack(orig.cam0, p0, 300, 0.01, 12, cv::noArray(), 5);
    std::vector<uchar> status;
    std::vector<float> err;
    cv::calcOpticalFlowPyrLK(orig.cam0, orig.cam1, p0, p1, status, err, cv::Size(21, 21), 3);
    std::vector<cv::Point2f> a, b;
    for (size_t i = 0; i < p0.size(); ++i)
      if (status[i] && err[i] < 20 && p1[i].x >= 3 && p1[i].y >= 3 && p1[i].x < 749 && p1[i].y < 477 && p0[i].x >= 3 &&
          p0[i].y >= 3 && p0[i].x < 749 && p0[i].y < 477)
        a.push_back(p0[i]), b.push_back(p1[i]);
    ASSERT_GT(a.size(), 100u);
    StereoEnhancer shared(withMode(Mode::kCombined));
    const StereoImages s = shared.process(in);
    StereoEnhancer alone(withMode(Mode::kCombined));
    const cv::Mat i0 = alone.processImage(in.cam0), i1 = alone.processImage(in.cam1);
    const double before = normalizedStereoDifference(in.cam0, in.cam1, a, b);
    const double after_shared = normalizedStereoDifference(s.cam0, s.cam1, a, b);
    const double after_alone = normalizedStereoDifference(i0, i1, a, b);
    std::printf(
        "gain %.2f, %zu matches: normalized |cam0-cam1| at matches: input %.3f, shared %.3f, "
        "independent %.3f\n",
        gain, a.size(), before, after_shared, after_alone);
    EXPECT_LT(after_shared, 1.5 * before + 0.05);
  }
}

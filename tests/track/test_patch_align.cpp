#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "synthetic_rig.h"
#include "track/patch_align.h"

using lmsckf::track::AlignTemplate;
using lmsckf::track::alignToTemplate;
using lmsckf::track::makeAlignTemplate;

namespace {
/// tex shifted by (dx, dy) (content at p moves to p + d), times gain plus offset.
cv::Mat shifted(const cv::Mat& tex, double dx, double dy, double gain, double offset) {
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::Mat out;
  cv::warpAffine(tex, out, M, tex.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  out.convertTo(out, -1, gain, offset);
  return out;
}
}  // namespace

TEST(PatchAlign, FindsTheBirthPositionDespiteGainAndDrift) {
  const cv::Mat tex = lmsckf::test::proceduralTexture(300, 300, 9);
  int found = 0, tried = 0;
  double worst = 0.0;
  std::vector<double> errs;
  for (int v = 60; v <= 240; v += 30) {
    for (int u = 60; u <= 240; u += 30) {
      AlignTemplate tpl;
      if (!makeAlignTemplate(tex, cv::Point2f(float(u), float(v)), 7, tpl)) continue;
      ++tried;
      // The scene moved by (3.3, -1.7) px and got 40 % darker; the KLT track
      // drifted 0.8 px off the true position.
      const cv::Mat cur = shifted(tex, 3.3, -1.7, 0.6, 10.0);
      const cv::Point2f truth(float(u + 3.3), float(v - 1.7));
      const auto a = alignToTemplate(cur, tpl, truth + cv::Point2f(0.6f, -0.5f));
      if (!a.converged) continue;
      ++found;
      worst = std::max(worst, double(std::hypot(a.p.x - truth.x, a.p.y - truth.y)));
      errs.push_back(double(std::hypot(a.p.x - truth.x, a.p.y - truth.y)));
    }
  }
  std::sort(errs.begin(), errs.end());
  ASSERT_GT(tried, 30);
  EXPECT_GE(found, tried * 9 / 10);
  // Bilinear sampling of a cubic-shifted 8-bit image: ~0.07 px typical, and
  // no patch ends more than half a pixel off.
  EXPECT_LT(errs[errs.size() / 2], 0.1);
  EXPECT_LT(errs[errs.size() * 9 / 10], 0.15);
  EXPECT_LT(worst, 0.5);
}

TEST(PatchAlign, RejectsEdgesFlatPatchesAndTheBorder) {
  cv::Mat edge(100, 100, CV_8UC1, cv::Scalar(40));
  edge(cv::Rect(50, 0, 50, 100)).setTo(200);  // a vertical step: no corner
  cv::GaussianBlur(edge, edge, cv::Size(5, 5), 1.0);
  AlignTemplate tpl;
  EXPECT_FALSE(makeAlignTemplate(edge, cv::Point2f(50.f, 50.f), 7, tpl));  // slide along the edge unobservable
  EXPECT_FALSE(makeAlignTemplate(cv::Mat(100, 100, CV_8UC1, cv::Scalar(90)), cv::Point2f(50.f, 50.f), 7, tpl));
  const cv::Mat tex = lmsckf::test::proceduralTexture(100, 100, 4);
  EXPECT_FALSE(makeAlignTemplate(tex, cv::Point2f(6.f, 50.f), 7, tpl));  // needs r + 1 px plus the bilinear pixel
  ASSERT_TRUE(makeAlignTemplate(tex, cv::Point2f(50.f, 50.f), 7, tpl));
  // The shift limit: 2.5 px off, the alignment returns to the point, unless it may only move 1 px.
  const auto near = alignToTemplate(tex, tpl, cv::Point2f(52.f, 51.5f), 10, 0.02, 4.0);
  ASSERT_TRUE(near.converged);
  EXPECT_LT(std::hypot(near.p.x - 50.f, near.p.y - 50.f), 0.1);
  EXPECT_FALSE(alignToTemplate(tex, tpl, cv::Point2f(52.f, 51.5f), 10, 0.02, 1.0).converged);
  const auto off_image = alignToTemplate(tex, tpl, cv::Point2f(3.f, 3.f));
  EXPECT_FALSE(off_image.converged);
}

#include <gtest/gtest.h>

#include <vector>

#include "synthetic_rig.h"
#include "track/patch_ncc.h"

using lmsckf::track::samplePatch;
using lmsckf::track::zncc;

TEST(PatchNcc, BilinearSampleAndBorder) {
  cv::Mat img(20, 20, CV_8UC1);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) img.at<uint8_t>(v, u) = uint8_t(3 * u + 7 * v);  // a plane: bilinear is exact
  std::vector<float> p(9);
  ASSERT_TRUE(samplePatch(img, cv::Point2f(5.25f, 8.5f), 1, p.data()));
  EXPECT_NEAR(p[4], 3 * 5.25 + 7 * 8.5, 1e-4);                           // centre
  EXPECT_NEAR(p[0], 3 * 4.25 + 7 * 7.5, 1e-4);                           // top left
  EXPECT_NEAR(p[8], 3 * 6.25 + 7 * 9.5, 1e-4);                           // bottom right
  EXPECT_FALSE(samplePatch(img, cv::Point2f(0.5f, 5.f), 1, p.data()));   // would read column -1
  EXPECT_FALSE(samplePatch(img, cv::Point2f(18.5f, 5.f), 1, p.data()));  // would read column 20
  EXPECT_TRUE(samplePatch(img, cv::Point2f(1.f, 1.f), 1, p.data()));
}

TEST(PatchNcc, GainInvariantAndSeparatesShiftedTexture) {
  const cv::Mat tex = lmsckf::test::proceduralTexture(200, 200, 5);
  cv::Mat darker;
  tex.convertTo(darker, -1, 0.3, 4.0);  // a light ramp: 30 % of the signal plus an offset
  const int r = 7, n = (2 * r + 1) * (2 * r + 1);
  std::vector<float> a(n), b(n), c(n);
  ASSERT_TRUE(samplePatch(tex, cv::Point2f(100.f, 100.f), r, a.data()));
  ASSERT_TRUE(samplePatch(darker, cv::Point2f(100.f, 100.f), r, b.data()));
  ASSERT_TRUE(samplePatch(tex, cv::Point2f(112.f, 100.f), r, c.data()));
  EXPECT_NEAR(zncc(a.data(), a.data(), n), 1.0, 1e-9);
  EXPECT_GT(zncc(a.data(), b.data(), n), 0.99);  // only 8-bit rounding differs
  EXPECT_LT(zncc(a.data(), c.data(), n), 0.8);   // other structure 12 px away
  const std::vector<float> flat(n, 50.f);
  EXPECT_EQ(zncc(a.data(), flat.data(), n), 0.0);
}

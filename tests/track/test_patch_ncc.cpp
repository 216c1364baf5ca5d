#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/image_noise.h"
#include "synthetic_rig.h"
#include "track/patch_ncc.h"

using lmsckf::track::directionalGradientZncc;
using lmsckf::track::samplePatch;
using lmsckf::track::zncc;
using lmsckf::track::ZnccResult;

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

TEST(PatchNcc, SampleEqualsTheScalarFormulaBitForBitUpToTheImageEdge) {
  // The vectorised rows must give exactly w00 a + w01 b + w10 c + w11 d, summed in that order, for every
  // radius (also those below one SIMD group) and at the last position that fits, where a wider read would
  // leave the image.
  const cv::Mat tex = lmsckf::test::proceduralTexture(40, 30, 11);
  for (int r = 1; r <= 9; ++r) {
    const int side = 2 * r + 1;
    std::vector<float> got(size_t(side * side));
    for (const cv::Point2f p : {cv::Point2f(float(r) + 0.37f, float(r) + 0.81f), cv::Point2f(20.5f, 14.25f),
                                cv::Point2f(float(tex.cols - r - 2) + 0.99f, float(tex.rows - r - 2) + 0.5f)}) {
      ASSERT_TRUE(samplePatch(tex, p, r, got.data())) << "r " << r << " at " << p;
      const int x0 = int(std::floor(p.x)), y0 = int(std::floor(p.y));
      const float ax = p.x - float(x0), ay = p.y - float(y0);
      const float w00 = (1.f - ax) * (1.f - ay), w01 = ax * (1.f - ay), w10 = (1.f - ax) * ay, w11 = ax * ay;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const auto at = [&](int v, int u) { return float(tex.at<uint8_t>(v, u)); };
          const int u = x0 + dx, v = y0 + dy;
          const float want = w00 * at(v, u) + w01 * at(v, u + 1) + w10 * at(v + 1, u) + w11 * at(v + 1, u + 1);
          ASSERT_EQ(got[size_t((dy + r) * side + dx + r)], want) << "r " << r << " at " << p << " dx " << dx;
        }
    }
    EXPECT_FALSE(samplePatch(tex, cv::Point2f(float(tex.cols - r - 1), 10.f), r, got.data())) << r;
  }
}

TEST(PatchNcc, ZnccEqualsTheScalarSumsBitForBitAndTheTemplateEqualsIt) {
  // znccWithVariances (two lanes) and ZnccTemplate::match2 (two candidates a lane) must give exactly the
  // five sequential double sums of the plain loop, for patch sizes with and without a remainder after the
  // groups of four, and the same patch twice.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> grey(0.f, 255.f);
  for (const int n : {1, 3, 4, 7, 81, 225}) {
    const size_t len = static_cast<size_t>(n);
    std::vector<float> a(len), b(len), c(len);
    for (int i = 0; i < n; ++i) {
      a[size_t(i)] = grey(rng);
      b[size_t(i)] = 0.5f * a[size_t(i)] + 0.5f * grey(rng);
      c[size_t(i)] = grey(rng);
    }
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (int i = 0; i < n; ++i) {
      const double x = a[size_t(i)], y = b[size_t(i)];
      sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y;
    }
    const double ma = sa / n, mb = sb / n, va = saa / n - ma * ma, vb = sbb / n - mb * mb;
    const ZnccResult z = lmsckf::track::znccWithVariances(a.data(), b.data(), n);
    EXPECT_EQ(z.var_a, va) << n;
    EXPECT_EQ(z.var_b, vb) << n;
    if (n > 1) {
      EXPECT_EQ(z.zncc, (sab / n - ma * mb) / std::sqrt(va * vb)) << n;
    }
    lmsckf::track::ZnccTemplate t;
    t.set(a.data(), n);
    ZnccResult zb, zc, zb2, zb3;
    t.match2(b.data(), c.data(), zb, zc);
    t.match2(b.data(), b.data(), zb2, zb3);
    const ZnccResult want_c = lmsckf::track::znccWithVariances(a.data(), c.data(), n);
    for (const ZnccResult& got : {zb, zb2, zb3}) {
      EXPECT_EQ(got.zncc, z.zncc) << n;
      EXPECT_EQ(got.var_a, z.var_a) << n;
      EXPECT_EQ(got.var_b, z.var_b) << n;
    }
    EXPECT_EQ(zc.zncc, want_c.zncc) << n;
    EXPECT_EQ(zc.var_b, want_c.var_b) << n;
  }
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

TEST(PatchNcc, NoiseAwareThresholdFollowsTheAttenuation) {
  using lmsckf::track::bilinearNoiseGain;
  using lmsckf::track::znccAccepts;
  using lmsckf::track::znccWithVariances;
  EXPECT_DOUBLE_EQ(bilinearNoiseGain(cv::Point2f(3.f, 4.f)), 1.0);
  EXPECT_DOUBLE_EQ(bilinearNoiseGain(cv::Point2f(3.5f, 4.5f)), 0.25);
  // The same texture patch twice, with independent noise of sigma 12 grey:
  // the correlation of this perfect match falls to what the noise leaves.
  const cv::Mat tex = lmsckf::test::proceduralTexture(200, 200, 5);
  cv::Mat noisy_a, noisy_b, noise(tex.size(), CV_16SC1);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 12.0);
  cv::Mat t16;
  tex.convertTo(t16, CV_16SC1);
  cv::Mat(t16 + noise).convertTo(noisy_a, CV_8UC1);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 12.0);
  cv::Mat(t16 + noise).convertTo(noisy_b, CV_8UC1);
  const int r = 7, n = (2 * r + 1) * (2 * r + 1);
  std::vector<float> a(n), b(n), c(n);
  int accepted_aware = 0, accepted_fixed = 0, look_alike_accepted = 0, patches = 0;
  for (int v = 20; v < 180; v += 16) {
    for (int u = 20; u < 168; u += 16) {
      ASSERT_TRUE(samplePatch(noisy_a, cv::Point2f(float(u), float(v)), r, a.data()));
      ASSERT_TRUE(samplePatch(noisy_b, cv::Point2f(float(u), float(v)), r, b.data()));
      ASSERT_TRUE(samplePatch(noisy_b, cv::Point2f(float(u + 12), float(v)), r, c.data()));
      const auto z = znccWithVariances(a.data(), b.data(), n);
      ++patches;
      accepted_fixed += z.zncc >= 0.95;
      accepted_aware += znccAccepts(z, 0.95, 144.0, 144.0, 0.5);
      look_alike_accepted += znccAccepts(znccWithVariances(a.data(), c.data(), n), 0.95, 144.0, 144.0, 0.5);
    }
  }
  EXPECT_LT(accepted_fixed, patches / 2);       // a fixed 0.95 starves the noisy frame
  EXPECT_GT(accepted_aware, 8 * patches / 10);  // the noise-aware one keeps the true matches
  EXPECT_EQ(look_alike_accepted, 0);            // and still rejects structure 12 px away
  // Without noise the test is the plain threshold.
  const auto same = znccWithVariances(a.data(), a.data(), n);
  EXPECT_TRUE(znccAccepts(same, 0.95, 0.0, 0.0, 0.5));
  ZnccResult low;
  low.zncc = 0.9;
  low.var_a = low.var_b = 400.0;
  EXPECT_FALSE(znccAccepts(low, 0.95, 0.0, 0.0, 0.5));
  // The floor: a patch that is mostly noise lowers the threshold at most to min_factor.
  low.zncc = 0.5;
  EXPECT_FALSE(znccAccepts(low, 0.95, 390.0, 390.0, 0.8));
  EXPECT_TRUE(znccAccepts(low, 0.95, 390.0, 390.0, 0.5));
}

TEST(PatchNcc, GradientZnccAlongTheEpipolarLineNeedsStructureAcrossIt) {
  // 15x15 patches (r = 7). Texture seen by two cameras with independent noise:
  // the derivatives along x correlate. An edge along x (no structure across the
  // line) with the same noise: its x-derivatives are noise only, the ordinary
  // ZNCC stays high but the gradient ZNCC does not.
  const int r = 7, side = 2 * r + 1, n = side * side, inner = (2 * r - 1) * (2 * r - 1);
  std::mt19937 rng(9);
  std::normal_distribution<float> noise(0.f, 1.5f);
  std::vector<float> tex(n), a(n), b(n), ga(inner), gb(inner);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      tex[size_t(y * side + x)] = float(40.0 + 20.0 * std::sin(0.9 * x) * std::cos(0.7 * y));
  for (int i = 0; i < n; ++i) {
    a[size_t(i)] = tex[size_t(i)] + noise(rng);
    b[size_t(i)] = tex[size_t(i)] + noise(rng);
  }
  EXPECT_GT(directionalGradientZncc(a.data(), b.data(), r, 1.0, 0.0, ga.data(), gb.data()), 0.9);
  // The same texture shifted by 3 px along x: the derivatives no longer line up.
  std::vector<float> shifted(n);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      shifted[size_t(y * side + x)] = float(40.0 + 20.0 * std::sin(0.9 * (x + 3)) * std::cos(0.7 * y)) + noise(rng);
  EXPECT_LT(directionalGradientZncc(a.data(), shifted.data(), r, 1.0, 0.0, ga.data(), gb.data()), 0.2);
  std::vector<float> ea(n), eb(n);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const float edge = y < r ? 20.f : 60.f;
      ea[size_t(y * side + x)] = edge + noise(rng);
      eb[size_t(y * side + x)] = edge + noise(rng);
    }
  EXPECT_GT(zncc(ea.data(), eb.data(), n), 0.95);
  EXPECT_LT(std::abs(directionalGradientZncc(ea.data(), eb.data(), r, 1.0, 0.0, ga.data(), gb.data())), 0.3);
  // Across the edge (along y) the derivative is signal.
  EXPECT_GT(directionalGradientZncc(ea.data(), eb.data(), r, 0.0, 1.0, ga.data(), gb.data()), 0.9);
  // Flat patches and r < 2 give 0.
  std::vector<float> flat(n, 30.f);
  EXPECT_EQ(directionalGradientZncc(flat.data(), flat.data(), r, 1.0, 0.0, ga.data(), gb.data()), 0.0);
  EXPECT_EQ(directionalGradientZncc(a.data(), b.data(), 1, 1.0, 0.0, ga.data(), gb.data()), 0.0);
}

TEST(PatchNcc, NoiseVarianceFromZnccInvertsTheAttenuationAndMeasuresLowPassNoise) {
  using lmsckf::track::noiseVarianceFromZncc;
  using lmsckf::track::znccWithVariances;
  // Exact inversion of sqrt((1 - n / var_a)(1 - n / var_b)).
  for (const double n : {0.0, 5.0, 40.0, 90.0}) {
    ZnccResult z;
    z.var_a = 100.0;
    z.var_b = 150.0;
    z.zncc = std::sqrt((1.0 - n / z.var_a) * (1.0 - n / z.var_b));
    EXPECT_NEAR(noiseVarianceFromZncc(z), n, 1e-6);
  }
  ZnccResult anti;
  anti.var_a = 50.0;
  anti.var_b = 80.0;
  anti.zncc = -0.3;
  EXPECT_DOUBLE_EQ(noiseVarianceFromZncc(anti), 50.0);  // nothing correlates: all noise

  // Two copies of a textured image with independent low-pass noise (white
  // noise blurred by 2 px, as the enhancer's denoising leaves it), total noise
  // sigma 8: the Laplacian estimate sees almost none of it, the median over
  // patch pairs of noiseVarianceFromZncc sees the variance the ZNCC tests
  // meet (the noise inside a 15 px patch: its variance minus the patch mean's).
  const cv::Mat tex = lmsckf::test::proceduralTexture(400, 300, 5);
  const cv::Mat a = lmsckf::test::withLowPassNoise(tex, 0.0, 8.0, 2.0, 1);
  const cv::Mat b = lmsckf::test::withLowPassNoise(tex, 0.0, 8.0, 2.0, 2);
  EXPECT_LT(lmsckf::noiseSigmaGrey(a), 2.0);
  std::vector<double> n;
  std::vector<float> pa(225), pb(225);
  for (int v = 20; v < 280; v += 15)
    for (int u = 20; u < 380; u += 15) {
      ASSERT_TRUE(samplePatch(a, cv::Point2f(float(u), float(v)), 7, pa.data()));
      ASSERT_TRUE(samplePatch(b, cv::Point2f(float(u), float(v)), 7, pb.data()));
      const ZnccResult z = znccWithVariances(pa.data(), pb.data(), 225);
      if (z.var_a > 4.0 * 64.0) n.push_back(noiseVarianceFromZncc(z));  // patches with texture
    }
  ASSERT_GT(n.size(), 100u);
  std::nth_element(n.begin(), n.begin() + long(n.size() / 2), n.end());
  // The in-patch part of the blurred noise: its autocorrelation is a Gaussian of sigma 2 sqrt(2) px, so the
  // mean of a 15x15 patch keeps (sqrt(2 pi) 2 sqrt(2) / 15)^2 = 22 % of its variance.
  EXPECT_NEAR(std::sqrt(n[n.size() / 2]), 8.0 * std::sqrt(1.0 - 0.22), 0.8);
}

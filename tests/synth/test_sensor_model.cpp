// The EMVA 1288 sensor model: photon transfer, fixed-pattern noise, row noise,
// gain, and the Poisson regime, on flat synthetic signals (no rendering).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <opencv2/core.hpp>
#include <vector>

#include "synth/sensor_model.h"

namespace lmsckf::synth {
namespace {

SensorConfig flatConfig() {
  SensorConfig c;
  c.model = "emva1288";
  c.full_well_e = 6000.0;  // K = 0.0425 DN/e- at gain 1
  c.read_noise_e = 10.0;
  c.black_level_dn = 10.0;  // no clipping of the dark noise
  c.dsnu_e = 20.0;
  c.prnu = 0.02;
  return c;
}

cv::Mat flat(double signal_dn, int rows = 200, int cols = 200) {
  return cv::Mat(rows, cols, CV_32F, cv::Scalar(signal_dn));
}

// EMVA 1288 difference method: mean of the pair and half the variance of the
// difference (the fixed pattern cancels).
void pairStats(const cv::Mat& a, const cv::Mat& b, double black, double& mean, double& var) {
  cv::Mat fa, fb;
  a.convertTo(fa, CV_64F);
  b.convertTo(fb, CV_64F);
  mean = 0.5 * (cv::mean(fa)[0] + cv::mean(fb)[0]) - black;
  cv::Scalar m, s;
  cv::meanStdDev(fa - fb, m, s);
  var = 0.5 * s[0] * s[0];
}

double stddev(const std::vector<double>& x) {
  const double m = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

TEST(SynthSensorModel, PhotonTransferCurveIsLinearWithSlopeKAndReadNoiseIntercept) {
  const SensorConfig c = flatConfig();
  const FrameExposure x{c.exposure_ms, 2.0};
  const double K = c.systemGain(x.gain);  // 0.085 DN/e-
  const FixedPattern fp = FixedPattern::build(c, 200, 200, 42);
  std::vector<double> mu, var;
  for (double s : {5.0, 10.0, 20.0, 35.0, 50.0, 70.0, 90.0}) {
    const cv::Mat a = applySensorEmva(flat(s), c, fp, x, 1000 + static_cast<uint64_t>(s));
    const cv::Mat b = applySensorEmva(flat(s), c, fp, x, 2000 + static_cast<uint64_t>(s));
    double m, v;
    pairStats(a, b, c.black_level_dn, m, v);
    EXPECT_NEAR(m, 2.0 * s, 0.02 * 2.0 * s + 0.1);  // mean grey = gain x signal above black
    mu.push_back(m);
    var.push_back(v);
  }
  // Least-squares line var = slope * mu + intercept.
  const double n = static_cast<double>(mu.size());
  const double mx = std::accumulate(mu.begin(), mu.end(), 0.0) / n;
  const double my = std::accumulate(var.begin(), var.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0, worst = 0.0;
  for (size_t i = 0; i < mu.size(); ++i) sxy += (mu[i] - mx) * (var[i] - my), sxx += (mu[i] - mx) * (mu[i] - mx);
  const double slope = sxy / sxx, intercept = my - slope * mx;
  for (size_t i = 0; i < mu.size(); ++i) worst = std::max(worst, std::abs(var[i] - slope * mu[i] - intercept));
  EXPECT_NEAR(slope, K, 0.03 * K);
  // Intercept: read noise in DN plus the quantization noise 1/12 DN^2.
  const double intercept_expected = K * K * c.read_noise_e * c.read_noise_e + 1.0 / 12.0;
  EXPECT_NEAR(intercept, intercept_expected, 0.12 * intercept_expected);
  EXPECT_LT(worst, 0.05 * var.back());  // linear: no point off the line by more than 5 % of the top variance
}

TEST(SynthSensorModel, FewElectronsArePoisson) {
  SensorConfig c = flatConfig();
  c.read_noise_e = 0.0, c.dsnu_e = 0.0, c.prnu = 0.0;
  c.full_well_e = 255.0;  // K = 1 DN/e-: every electron is one grey level
  const FixedPattern fp = FixedPattern::build(c, 300, 300, 1);
  const cv::Mat img = applySensorEmva(flat(4.0, 300, 300), c, fp, FrameExposure{c.exposure_ms, 1.0}, 7);
  cv::Mat f;
  img.convertTo(f, CV_64F, 1.0, -c.black_level_dn);
  cv::Scalar m, s;
  cv::meanStdDev(f, m, s);
  EXPECT_NEAR(m[0], 4.0, 0.03);
  EXPECT_NEAR(s[0] * s[0], 4.0, 0.08);
  const double zeros = static_cast<double>(cv::countNonZero(img == static_cast<uint8_t>(c.black_level_dn))) / f.total();
  EXPECT_NEAR(zeros, std::exp(-4.0), 0.003);  // P(0) of Poisson(4) = 0.0183; a Gaussian would give 0.023
}

TEST(SynthSensorModel, FixedPatternIsTheSameEveryFrameAndDiffersBetweenSeeds) {
  SensorConfig c = flatConfig();
  c.column_fpn_e = 8.0;
  const FixedPattern a = FixedPattern::build(c, 400, 300, 5), a2 = FixedPattern::build(c, 400, 300, 5);
  const FixedPattern b = FixedPattern::build(c, 400, 300, 6);
  EXPECT_EQ(cv::norm(a.dsnu_e, a2.dsnu_e, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.prnu_gain, a2.prnu_gain, cv::NORM_INF), 0.0);
  cv::Scalar m, s;
  cv::meanStdDev(a.dsnu_e, m, s);
  EXPECT_NEAR(s[0], std::hypot(c.dsnu_e, c.column_fpn_e), 0.06 * std::hypot(c.dsnu_e, c.column_fpn_e));
  cv::meanStdDev(a.prnu_gain, m, s);
  EXPECT_NEAR(m[0], 1.0, 0.001);
  EXPECT_NEAR(s[0], c.prnu, 0.02 * c.prnu);
  // Another seed: an uncorrelated pattern.
  cv::Mat prod;
  cv::multiply(a.dsnu_e, b.dsnu_e, prod);
  cv::Scalar sa, sb, mm;
  cv::meanStdDev(a.dsnu_e, mm, sa);
  cv::meanStdDev(b.dsnu_e, mm, sb);
  EXPECT_LT(std::abs(cv::mean(prod)[0] / (sa[0] * sb[0])), 0.1);

  // In the dark with no temporal noise source the frames are the pattern itself,
  // identical whatever the frame's noise seed.
  SensorConfig dark = c;
  dark.read_noise_e = 0.0;
  dark.black_level_dn = 40.0;
  dark.full_well_e = 1000.0;  // K = 0.255 DN/e-: the DSNU is visible in 8 bit
  const FixedPattern p = FixedPattern::build(dark, 400, 300, 5);
  const FrameExposure x{5.0, 1.0};
  const cv::Mat f1 = applySensorEmva(flat(0.0, 300, 400), dark, p, x, 11);
  const cv::Mat f2 = applySensorEmva(flat(0.0, 300, 400), dark, p, x, 12);
  EXPECT_EQ(cv::norm(f1, f2, cv::NORM_INF), 0.0);
  cv::meanStdDev(f1, m, s);
  EXPECT_NEAR(s[0], 0.255 * std::hypot(c.dsnu_e, c.column_fpn_e), 0.3);

  // PRNU: the average of two bright frames follows the gain pattern.
  SensorConfig bright = c;
  bright.prnu = 0.05;
  const FixedPattern q = FixedPattern::build(bright, 200, 200, 9);
  const cv::Mat g1 = applySensorEmva(flat(150.0), bright, q, x, 21),
                g2 = applySensorEmva(flat(150.0), bright, q, x, 22);
  cv::Mat avg, gain;
  cv::addWeighted(g1, 0.5, g2, 0.5, 0.0, avg, CV_64F);
  q.prnu_gain.convertTo(gain, CV_64F);
  cv::Scalar ma, mg, sa2, sg;
  cv::meanStdDev(avg, ma, sa2);
  cv::meanStdDev(gain, mg, sg);
  cv::Mat cov;
  cv::multiply(avg - ma[0], gain - mg[0], cov);
  EXPECT_GT(cv::mean(cov)[0] / (sa2[0] * sg[0]), 0.8);
}

TEST(SynthSensorModel, RowNoiseIsAnOffsetPerRowNewEachFrame) {
  SensorConfig c = flatConfig();
  c.dsnu_e = 0.0, c.prnu = 0.0, c.read_noise_e = 5.0;
  c.row_noise_e = 40.0;
  const FrameExposure x{5.0, 2.0};
  const double K = c.systemGain(x.gain);
  const FixedPattern fp = FixedPattern::build(c, 752, 480, 3);
  const cv::Mat a = applySensorEmva(flat(40.0, 480, 752), c, fp, x, 31);
  const cv::Mat b = applySensorEmva(flat(40.0, 480, 752), c, fp, x, 32);
  cv::Mat rows_a, rows_b, cols_a;
  cv::reduce(a, rows_a, 1, cv::REDUCE_AVG, CV_64F);
  cv::reduce(b, rows_b, 1, cv::REDUCE_AVG, CV_64F);
  cv::reduce(a, cols_a, 0, cv::REDUCE_AVG, CV_64F);
  const std::vector<double> ra(rows_a.begin<double>(), rows_a.end<double>());
  const std::vector<double> rb(rows_b.begin<double>(), rows_b.end<double>());
  const std::vector<double> ca(cols_a.begin<double>(), cols_a.end<double>());
  // Pixel noise averages out along a row (752 pixels); the row offset does not.
  EXPECT_NEAR(stddev(ra), K * c.row_noise_e, 0.1 * K * c.row_noise_e);
  EXPECT_LT(stddev(ca), 0.2 * K * c.row_noise_e);
  double cross = 0.0;
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / ra.size();
  const double mb = std::accumulate(rb.begin(), rb.end(), 0.0) / rb.size();
  for (size_t i = 0; i < ra.size(); ++i) cross += (ra[i] - ma) * (rb[i] - mb);
  EXPECT_LT(std::abs(cross / (ra.size() - 1) / (stddev(ra) * stddev(rb))), 0.15);  // temporal, not fixed
}

TEST(SynthSensorModel, AnalogGainMultipliesTheNoiseInGreyLevels) {
  SensorConfig c = flatConfig();
  c.dsnu_e = 0.0, c.prnu = 0.0, c.read_noise_e = 20.0;
  c.black_level_dn = 30.0;
  const FixedPattern fp = FixedPattern::build(c, 200, 200, 3);
  double sd[2], mean[2];
  const double gains[2] = {1.0, 4.0};
  for (int i = 0; i < 2; ++i) {
    // Same electrons (light x exposure) at both gains: only the conversion changes.
    const FrameExposure x{5.0, gains[i]};
    const cv::Mat a = applySensorEmva(flat(10.0), c, fp, x, 41), b = applySensorEmva(flat(10.0), c, fp, x, 42);
    double v;
    pairStats(a, b, c.black_level_dn, mean[i], v);
    sd[i] = std::sqrt(v - 1.0 / 12.0);  // without the quantization, which the gain does not scale
  }
  EXPECT_NEAR(mean[1] / mean[0], 4.0, 0.05);
  EXPECT_NEAR(sd[1] / sd[0], 4.0, 0.2);
  // Expected at gain 1: K * sqrt(shot + read^2) with 235 photo-electrons.
  const double K = c.systemGain(1.0);
  EXPECT_NEAR(sd[0], K * std::sqrt(10.0 * 6000.0 / 255.0 + 400.0), 0.08 * K * std::sqrt(235.3 + 400.0));
}

TEST(SynthSensorModel, MeanGreyOfTheMeteringMatchesTheRenderedMean) {
  SensorConfig c = flatConfig();
  c.dark_current_eps = 2000.0;
  const FixedPattern fp = FixedPattern::build(c, 200, 200, 3);
  const FrameExposure x{12.0, 3.0};
  // Signal is given at nominal exposure to emvaMeanGrey and with the exposure to the sensor.
  const cv::Mat img = applySensorEmva(flat(20.0 * 12.0 / 5.0), c, fp, x, 5);
  EXPECT_NEAR(cv::mean(img)[0], emvaMeanGrey(c, 20.0, x), 0.3);
}

}  // namespace
}  // namespace lmsckf::synth

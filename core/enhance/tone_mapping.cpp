#include "enhance/tone_mapping.h"

#include <algorithm>
#include <cmath>

namespace lmsckf::enhance {
namespace {

size_t rankOf(double pct, size_t n) {
  const double r = std::round(pct / 100.0 * static_cast<double>(n - 1));
  return static_cast<size_t>(std::clamp(r, 0.0, static_cast<double>(n - 1)));
}

uint8_t stretchValue(double g, const Stretch& s) {
  if (s.degenerate()) return 128;
  double t = std::clamp((g - s.g_lo) / (s.g_hi - s.g_lo), 0.0, 1.0);
  if (s.gamma != 1.0) t = std::pow(t, s.gamma);
  return static_cast<uint8_t>(std::clamp(std::lround(255.0 * t), 0L, 255L));
}

}  // namespace

double liftGamma(const Stretch& s, double g_median, double median_target) {
  if (!(median_target > 0) || s.degenerate()) return 1.0;
  const double t = (g_median - s.g_lo) / (s.g_hi - s.g_lo);
  if (t >= 1.0) return 1.0;
  if (t <= 0.0) return kMinGamma;
  return std::clamp(std::log(median_target / 255.0) / std::log(t), kMinGamma, 1.0);
}

Stretch percentileStretch(const std::vector<cv::Mat>& g, double low_pct, double high_pct, double median_target) {
  std::vector<double> all;
  for (const cv::Mat& m : g) {
    CV_Assert(m.type() == CV_64F);
    for (int y = 0; y < m.rows; ++y) all.insert(all.end(), m.ptr<double>(y), m.ptr<double>(y) + m.cols);
  }
  CV_Assert(!all.empty());
  const size_t lo = rankOf(low_pct, all.size()), hi = rankOf(high_pct, all.size());
  std::nth_element(all.begin(), all.begin() + lo, all.end());
  Stretch s;
  s.g_lo = all[lo];
  std::nth_element(all.begin(), all.begin() + hi, all.end());
  s.g_hi = all[hi];
  if (median_target > 0) {
    const size_t mid = rankOf(50.0, all.size());
    std::nth_element(all.begin(), all.begin() + mid, all.end());
    s.gamma = liftGamma(s, all[mid], median_target);
  }
  return s;
}

cv::Mat applyStretch(const cv::Mat& g, const Stretch& s) {
  cv::Mat out(g.size(), CV_8UC1);
  for (int y = 0; y < g.rows; ++y) {
    const double* in = g.ptr<double>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < g.cols; ++x) o[x] = stretchValue(in[x], s);
  }
  return out;
}

Stretch stretchFromCodes(const std::vector<uint32_t>& histogram, const FastHomomorphic& f, double low_pct,
                         double high_pct, double median_target) {
  uint64_t n = 0;
  for (uint32_t c : histogram) n += c;
  CV_Assert(n > 0);
  const uint64_t lo = rankOf(low_pct, n), hi = rankOf(high_pct, n), mid = rankOf(50.0, n);
  Stretch s;
  double g_mid = 0;
  uint64_t cum = 0;
  bool have_lo = false, have_mid = false;
  for (size_t q = 0; q < histogram.size(); ++q) {
    cum += histogram[q];
    if (!have_lo && cum > lo) {
      s.g_lo = std::expm1(f.codeToLog(static_cast<int>(q)));
      have_lo = true;
    }
    if (!have_mid && cum > mid) {
      g_mid = std::expm1(f.codeToLog(static_cast<int>(q)));
      have_mid = true;
    }
    if (cum > hi) {
      s.g_hi = std::expm1(f.codeToLog(static_cast<int>(q)));
      break;
    }
  }
  s.gamma = liftGamma(s, g_mid, median_target);
  return s;
}

void buildCodeLut(const FastHomomorphic& f, const Stretch& s, std::vector<uint8_t>& lut) {
  lut.resize(FastHomomorphic::kCodes);
  if (s.degenerate()) {
    std::fill(lut.begin(), lut.end(), uint8_t{128});
    return;
  }
  // The mapping is monotone, so the table is 256 runs: output k starts at the
  // first code whose value rounds to k, i.e. 255 t^gamma >= k - 0.5. Solving
  // for the code (256 log/pow calls) instead of evaluating every code between
  // the percentiles (thousands of expm1/pow calls) keeps the lift free.
  const double inv_gamma = 1.0 / s.gamma;
  int q = 0;
  for (int k = 0; k < 256; ++k) {
    int q_next = FastHomomorphic::kCodes;
    if (k < 255) {
      const double t = std::pow((k + 0.5) / 255.0, inv_gamma);
      const double h = std::log1p(s.g_lo + t * (s.g_hi - s.g_lo));
      // first code with codeToLog(code) >= h (codeToLog is affine and increasing)
      double c = std::ceil(f.logToCode(h));
      c = std::clamp(c, static_cast<double>(q), static_cast<double>(FastHomomorphic::kCodes));
      q_next = static_cast<int>(c);
    }
    std::fill(lut.begin() + q, lut.begin() + q_next, static_cast<uint8_t>(k));
    q = q_next;
  }
}

}  // namespace lmsckf::enhance

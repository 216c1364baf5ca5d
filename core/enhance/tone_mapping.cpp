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
  const double v = 255.0 * (g - s.g_lo) / (s.g_hi - s.g_lo);
  return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

}  // namespace

Stretch percentileStretch(const std::vector<cv::Mat>& g, double low_pct, double high_pct) {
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
                         double high_pct) {
  uint64_t n = 0;
  for (uint32_t c : histogram) n += c;
  CV_Assert(n > 0);
  const uint64_t lo = rankOf(low_pct, n), hi = rankOf(high_pct, n);
  Stretch s;
  uint64_t cum = 0;
  bool have_lo = false;
  for (size_t q = 0; q < histogram.size(); ++q) {
    cum += histogram[q];
    if (!have_lo && cum > lo) {
      s.g_lo = std::expm1(f.codeToLog(static_cast<int>(q)));
      have_lo = true;
    }
    if (cum > hi) {
      s.g_hi = std::expm1(f.codeToLog(static_cast<int>(q)));
      break;
    }
  }
  return s;
}

void buildCodeLut(const FastHomomorphic& f, const Stretch& s, std::vector<uint8_t>& lut) {
  lut.resize(FastHomomorphic::kCodes);
  // Below g_lo and above g_hi the table saturates: only the codes in between need exp().
  const double h_lo = std::log1p(s.g_lo), h_hi = std::log1p(s.g_hi);
  for (int q = 0; q < FastHomomorphic::kCodes; ++q) {
    const double h = f.codeToLog(q);
    if (s.degenerate())
      lut[q] = 128;
    else if (h <= h_lo)
      lut[q] = 0;
    else if (h >= h_hi)
      lut[q] = 255;
    else
      lut[q] = stretchValue(std::expm1(h), s);
  }
}

}  // namespace lmsckf::enhance

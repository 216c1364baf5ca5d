#include "enhance/noise_suppression.h"

#include <algorithm>
#include <cmath>

namespace lmsckf::enhance {

double denoiseSigmaPx(double sigma_log, double target, double min_sigma_px, double max_sigma_px) {
  if (!(sigma_log > 0) || !(target > 0)) return 0.0;
  const double s = sigma_log / (2.0 * std::sqrt(M_PI) * target);
  if (s < min_sigma_px) return 0.0;
  return std::min(s, max_sigma_px);
}

void FixedPointBlur::setKernel(double sigma_px) {
  if (sigma_px == sigma_) return;
  sigma_ = sigma_px;
  // Weights summing to 16 per axis keep both passes in 16-bit lanes
  // (255 x 16 x 16 = 65280); the taps that round to zero are dropped.
  const int r_max = std::clamp(static_cast<int>(std::ceil(3.0 * sigma_px)), 1, 6);
  std::vector<double> g(2 * r_max + 1);
  double sum = 0;
  for (int k = -r_max; k <= r_max; ++k) sum += g[k + r_max] = std::exp(-0.5 * k * k / (sigma_px * sigma_px));
  std::vector<int> w(2 * r_max + 1);
  int total = 0;
  for (int k = 0; k <= 2 * r_max; ++k) total += w[k] = static_cast<int>(std::lround(16.0 * g[k] / sum));
  w[r_max] += 16 - total;  // exact sum: a flat image stays flat
  int r = r_max;
  while (r > 1 && w[r_max - r] == 0) --r;
  w_.assign(w.begin() + (r_max - r), w.begin() + (r_max + r + 1));
}

double FixedPointBlur::noiseGain(double sigma_px) {
  if (!(sigma_px > 0)) return 1.0;
  setKernel(sigma_px);
  double w2 = 0;  // separable: ||w x w||_2 = ||w||_2^2
  for (int w : w_) w2 += (w / 16.0) * (w / 16.0);
  return w2;
}

void FixedPointBlur::apply(const cv::Mat& mono8, double sigma_px, cv::Mat& out16) {
  CV_Assert(mono8.type() == CV_8UC1 && !mono8.empty() && sigma_px > 0 && sigma_px <= 4.0);
  setKernel(sigma_px);
  const int r = static_cast<int>(w_.size()) / 2, w = mono8.cols, h = mono8.rows;
  CV_Assert(w > r && h > r);
  horiz_.create(h, w, CV_16UC1);
  row_pad_.resize(static_cast<size_t>(w + 2 * r));
  // Horizontal pass: 16 x grey (weights sum 16), exact.
  for (int y = 0; y < h; ++y) {
    const uint8_t* in = mono8.ptr<uint8_t>(y);
    uint8_t* p = row_pad_.data();
    std::copy(in, in + w, p + r);
    for (int k = 1; k <= r; ++k) {
      p[r - k] = in[k];  // reflect-101
      p[r + w - 1 + k] = in[w - 1 - k];
    }
    uint16_t* __restrict o = horiz_.ptr<uint16_t>(y);
    const uint16_t w0 = static_cast<uint16_t>(w_[r]);
    const uint8_t* __restrict c = p + r;
    for (int x = 0; x < w; ++x) o[x] = static_cast<uint16_t>(w0 * c[x]);
    // Symmetric kernel: one multiply per pair of taps.
    for (int k = 1; k <= r; ++k) {
      const uint16_t wk = static_cast<uint16_t>(w_[r + k]);
      const uint8_t* __restrict a = p + r - k;
      const uint8_t* __restrict b = p + r + k;
      for (int x = 0; x < w; ++x) o[x] = static_cast<uint16_t>(o[x] + wk * (a[x] + b[x]));
    }
  }
  // Vertical pass: 256 x grey <= 65280, rounded back to 16 x grey.
  out16.create(h, w, CV_16UC1);
  for (int y = 0; y < h; ++y) {
    uint16_t* __restrict o = out16.ptr<uint16_t>(y);
    const uint16_t w0 = static_cast<uint16_t>(w_[r]);
    const uint16_t* __restrict c = horiz_.ptr<uint16_t>(y);
    for (int x = 0; x < w; ++x) o[x] = static_cast<uint16_t>(8 + w0 * c[x]);
    auto reflect = [h](int yy) { return yy < 0 ? -yy : (yy >= h ? 2 * h - 2 - yy : yy); };
    for (int k = 1; k <= r; ++k) {
      const uint16_t wk = static_cast<uint16_t>(w_[r + k]);
      const uint16_t* __restrict a = horiz_.ptr<uint16_t>(reflect(y - k));
      const uint16_t* __restrict b = horiz_.ptr<uint16_t>(reflect(y + k));
      for (int x = 0; x < w; ++x) o[x] = static_cast<uint16_t>(o[x] + wk * (a[x] + b[x]));
    }
    for (int x = 0; x < w; ++x) o[x] = static_cast<uint16_t>(o[x] >> 4);
  }
}

}  // namespace lmsckf::enhance

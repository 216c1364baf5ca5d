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
  const int r = std::clamp(static_cast<int>(std::ceil(3.0 * sigma_px)), 1, 6);
  std::vector<double> g(2 * r + 1);
  double sum = 0;
  for (int k = -r; k <= r; ++k) sum += g[k + r] = std::exp(-0.5 * k * k / (sigma_px * sigma_px));
  w_.assign(2 * r + 1, 0);
  int total = 0;
  for (int k = 0; k <= 2 * r; ++k) total += w_[k] = static_cast<int>(std::lround(256.0 * g[k] / sum));
  w_[r] += 256 - total;  // exact sum 256: a flat image stays flat
}

double FixedPointBlur::noiseGain(double sigma_px) {
  if (!(sigma_px > 0)) return 1.0;
  setKernel(sigma_px);
  double w2 = 0;  // separable: ||w x w||_2 = ||w||_2^2
  for (int w : w_) w2 += (w / 256.0) * (w / 256.0);
  return w2;
}

void FixedPointBlur::apply(const cv::Mat& mono8, double sigma_px, cv::Mat& out16) {
  CV_Assert(mono8.type() == CV_8UC1 && !mono8.empty() && sigma_px > 0 && sigma_px <= 4.0);
  setKernel(sigma_px);
  const int r = static_cast<int>(w_.size()) / 2, w = mono8.cols, h = mono8.rows;
  CV_Assert(w > r && h > r);
  horiz_.create(h, w, CV_16UC1);
  row_pad_.resize(static_cast<size_t>(w + 2 * r));
  const int* wt = w_.data();
  const int taps = 2 * r + 1;
  for (int y = 0; y < h; ++y) {
    const uint8_t* in = mono8.ptr<uint8_t>(y);
    uint8_t* p = row_pad_.data();
    std::copy(in, in + w, p + r);
    for (int k = 1; k <= r; ++k) {
      p[r - k] = in[k];  // reflect-101
      p[r + w - 1 + k] = in[w - 1 - k];
    }
    uint16_t* __restrict o = horiz_.ptr<uint16_t>(y);
    for (int x = 0; x < w; ++x) o[x] = 0;
    for (int k = 0; k < taps; ++k) {  // <= 255 * 256: fits 16 bits
      const uint16_t wk = static_cast<uint16_t>(wt[k]);
      const uint8_t* __restrict s = p + k;
      for (int x = 0; x < w; ++x) o[x] = static_cast<uint16_t>(o[x] + wk * s[x]);
    }
  }
  out16.create(h, w, CV_16UC1);
  acc_.resize(static_cast<size_t>(w));
  // 256 x 256 x grey -> 16 x grey: shift by 12, rounded.
  for (int y = 0; y < h; ++y) {
    uint32_t* __restrict a = acc_.data();
    for (int x = 0; x < w; ++x) a[x] = 1u << 11;
    for (int k = -r; k <= r; ++k) {
      int yy = y + k;
      yy = yy < 0 ? -yy : (yy >= h ? 2 * h - 2 - yy : yy);
      const uint32_t wk = static_cast<uint32_t>(wt[k + r]);
      const uint16_t* __restrict s = horiz_.ptr<uint16_t>(yy);
      for (int x = 0; x < w; ++x) a[x] += wk * s[x];
    }
    uint16_t* __restrict o = out16.ptr<uint16_t>(y);
    for (int x = 0; x < w; ++x) o[x] = static_cast<uint16_t>(a[x] >> 12);
  }
}

}  // namespace lmsckf::enhance

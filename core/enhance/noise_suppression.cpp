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

namespace {

// Every kStride-th column (row) is sampled to measure the row (column) offsets:
// they are constant along the line, so a few dozen samples measure them well.
constexpr int kStride = 16;

// A local quadratic fit of v over 2w + 1 samples around each sample (the
// window shifted inside near the ends), evaluated at the sample, written to
// ref: a smooth scene, curved included, passes it unchanged, so v - ref keeps
// the banding and the noise. prefix: running sums of v, j v, j^2 v (n + 1 each).
// n >= 2 w + 1.
void quadraticSmooth(const double* v, int n, int w, std::vector<double>& prefix, double* ref) {
  prefix.assign(3 * (size_t(n) + 1), 0.0);
  double* p0 = prefix.data();
  double* p1 = p0 + n + 1;
  double* p2 = p1 + n + 1;
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;  // in registers: no store-to-load chain
  for (int j = 0; j < n; ++j) {
    p0[j + 1] = s0 += v[j];
    p1[j + 1] = s1 += j * v[j];
    p2[j + 1] = s2 += double(j) * j * v[j];
  }
  // f(k) = alpha + beta k + gamma k^2, k = j - c over k in [-w, w]: the odd
  // moments vanish, so beta = S1 / K2 and (alpha, gamma) solve
  // [N K2; K2 K4] (alpha, gamma) = (S0, S2).
  const double N = 2.0 * w + 1.0;
  const double K2 = w * (w + 1.0) * (2.0 * w + 1.0) / 3.0;
  const double K4 = w * (w + 1.0) * (2.0 * w + 1.0) * (3.0 * w * w + 3.0 * w - 1.0) / 15.0;
  const double det = N * K4 - K2 * K2;
  // Inside, k0 = 0: ref = alpha = (K4 S0 - K2 S2) / det, the Savitzky-Golay centre weights.
  const double a0 = K4 / det, a2 = K2 / det;
  for (int y = w; y < n - w; ++y) {
    const int lo = y - w, hi = y + w + 1;
    const double s0 = p0[hi] - p0[lo], s1j = p1[hi] - p1[lo], s2j = p2[hi] - p2[lo];
    ref[y] = a0 * s0 - a2 * (s2j - 2.0 * y * s1j + double(y) * y * s0);
  }
  // Near the ends: the fit of the first (last) full window, evaluated off its centre.
  for (const int c : {w, n - 1 - w}) {
    const int lo = c - w, hi = c + w + 1;
    const double s0 = p0[hi] - p0[lo], s1j = p1[hi] - p1[lo], s2j = p2[hi] - p2[lo];
    const double s1 = s1j - c * s0;                              // sum of (j - c) v_j
    const double s2 = s2j - 2.0 * c * s1j + double(c) * c * s0;  // sum of (j - c)^2 v_j
    const double alpha = (K4 * s0 - K2 * s2) / det, gamma = (N * s2 - K2 * s0) / det, beta = s1 / K2;
    const int from = c == w ? 0 : n - w, to = c == w ? w : n;
    for (int y = from; y < to; ++y) {
      const double k0 = y - c;
      ref[y] = alpha + beta * k0 + gamma * k0 * k0;
    }
  }
}

}  // namespace

BandingStats BandingRemoval::apply(cv::Mat& img16, int window_px, double noise_grey, double clip_factor) {
  CV_Assert(img16.type() == CV_16UC1 && window_px >= 1 && noise_grey > 0 && clip_factor > 0);
  BandingStats st;
  const int rows = img16.rows, cols = img16.cols;
  if (rows < 2 * window_px + 1 || cols < 2 * window_px + 1) return st;
  const double noise = noise_grey * kBlurScale, clip = clip_factor * noise;
  // Row offsets: along sampled columns, the deviation of each pixel from the
  // column's local fit, clipped (a scene edge across part of the row must not
  // become an offset of the whole row), averaged over the row.
  line_.resize(size_t(std::max(rows, cols)));
  ref_.resize(line_.size());
  row_sum_.assign(size_t(rows), 0.0);
  // The sampled columns, gathered row by row (one pass over the image).
  const int n_cols = (cols - kStride / 2 + kStride - 1) / kStride;
  columns_.resize(size_t(n_cols) * size_t(rows));
  for (int y = 0; y < rows; ++y) {
    const uint16_t* p = img16.ptr<uint16_t>(y) + kStride / 2;
    for (int k = 0; k < n_cols; ++k) columns_[size_t(k) * size_t(rows) + size_t(y)] = p[k * kStride];
  }
  for (int k = 0; k < n_cols; ++k) {
    const double* line = columns_.data() + size_t(k) * size_t(rows);
    quadraticSmooth(line, rows, window_px, prefix_, ref_.data());
    for (int y = 0; y < rows; ++y) row_sum_[size_t(y)] += std::clamp(line[y] - ref_[size_t(y)], -clip, clip);
  }
  col_sum_.assign(size_t(cols), 0.0);
  int n_rows = 0;
  for (int y = kStride / 2; y < rows; y += kStride, ++n_rows) {
    const uint16_t* p = img16.ptr<uint16_t>(y);
    for (int x = 0; x < cols; ++x) line_[size_t(x)] = p[x];
    quadraticSmooth(line_.data(), cols, window_px, prefix_, ref_.data());
    for (int x = 0; x < cols; ++x) col_sum_[size_t(x)] += std::clamp(line_[size_t(x)] - ref_[size_t(x)], -clip, clip);
  }
  // Each offset is a mean of `count` noisy samples (variance noise^2 / count):
  // scaled by the Wiener factor 1 - that / (their mean square), so that a
  // sensor without banding is left nearly as it is instead of getting stripes
  // of estimation noise, which the enhancer would amplify like any other.
  auto offsets = [noise](const std::vector<double>& sum, int count, std::vector<int>& off) {
    off.assign(sum.size(), 0);
    if (sum.empty() || count < 1) return 0.0;
    double ss = 0.0;
    for (const double v : sum) ss += (v / count) * (v / count);
    const double ms = ss / double(sum.size()), est = noise * noise / count;
    const double keep = ms > est ? 1.0 - est / ms : 0.0;
    for (size_t i = 0; i < sum.size(); ++i) off[i] = static_cast<int>(std::lround(keep * sum[i] / count));
    return std::sqrt(std::max(ms - est, 0.0)) / kBlurScale;
  };
  st.row_sigma = offsets(row_sum_, n_cols, row_off_);
  st.column_sigma = offsets(col_sum_, n_rows, col_off_);
  const int* co = col_off_.data();
  for (int y = 0; y < rows; ++y) {
    uint16_t* p = img16.ptr<uint16_t>(y);
    const int r = row_off_[size_t(y)];
    for (int x = 0; x < cols; ++x) p[x] = static_cast<uint16_t>(std::clamp(int(p[x]) - r - co[x], 0, kBlurMax));
  }
  return st;
}

}  // namespace lmsckf::enhance

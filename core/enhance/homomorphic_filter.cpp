#include "enhance/homomorphic_filter.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "enhance/noise_suppression.h"

namespace lmsckf::enhance {
namespace {

// Largest value of L = ln(1 + I) for 8-bit input.
const double kLogMax = std::log(256.0);

int roundUpEven(int n) {
  return n + (n & 1);
}

}  // namespace

double homomorphicGain(const HomomorphicParams& p, double u, double v) {
  const double d2 = u * u + v * v;
  return (p.r_h - p.r_l) * (1.0 - std::exp(-p.c * d2 / (p.d0 * p.d0))) + p.r_l;
}

cv::Mat homomorphicReferenceLog(const cv::Mat& mono8, const HomomorphicParams& p) {
  CV_Assert(mono8.type() == CV_8UC1 && !mono8.empty());
  cv::Mat log_img;
  mono8.convertTo(log_img, CV_64F);
  log_img += 1.0;
  cv::log(log_img, log_img);  // eq. (2)
  const int w2 = roundUpEven(mono8.cols), h2 = roundUpEven(mono8.rows);
  if (w2 != mono8.cols || h2 != mono8.rows)
    cv::copyMakeBorder(log_img, log_img, 0, h2 - mono8.rows, 0, w2 - mono8.cols, cv::BORDER_REFLECT);
  cv::Mat spectrum;
  cv::dct(log_img, spectrum);  // eq. (3)
  for (int v = 0; v < h2; ++v) {
    double* row = spectrum.ptr<double>(v);
    for (int u = 0; u < w2; ++u) row[u] *= homomorphicGain(p, u, v);  // eq. (4)
  }
  cv::Mat h;
  cv::idct(spectrum, h);  // eq. (5)
  return h(cv::Rect(0, 0, mono8.cols, mono8.rows)).clone();
}

cv::Point2d lowPassSigmaPx(const HomomorphicParams& p, int width, int height) {
  // exp(-c u^2/D0^2) with u = omega W / pi equals exp(-sigma^2 omega^2 / 2)
  // for sigma = sqrt(2c) W / (pi D0).
  const double k = std::sqrt(2.0 * p.c) / (M_PI * p.d0);
  return {k * roundUpEven(width), k * roundUpEven(height)};
}

int fastDownsampleFactor(const HomomorphicParams& p, int width, int height) {
  if (p.fast_downsample > 0) return p.fast_downsample;
  const cv::Point2d sigma = lowPassSigmaPx(p, width, height);
  // Keep the low-res blur >= ~3 coarse pixels so the bilinear upsampling
  // of the low-pass part stays far below one grey level of error.
  const double sigma_min = std::min(sigma.x, sigma.y);
  int s = 1;
  while (s < 8 && sigma_min / (2 * s) >= 3.0) s *= 2;
  return s;
}

FastHomomorphic::FastHomomorphic(const HomomorphicParams& p) : p_(p) {
  for (int i = 0; i < 256; ++i) lut_log_[i] = static_cast<float>(std::log1p(static_cast<double>(i)));
  // Fixed code grid covering every value h = rH L - (rH - rL) LP can take
  // for L, LP in [0, ln 256].
  const double k = p_.r_h - p_.r_l;
  double lo = 0, hi = 0;
  for (double l : {0.0, kLogMax})
    for (double lp : {0.0, kLogMax}) {
      lo = std::min(lo, p_.r_h * l - k * lp);
      hi = std::max(hi, p_.r_h * l - k * lp);
    }
  h_min_ = lo;
  code_scale_ = (kCodes - 1) / std::max(hi - lo, 1e-9);
  // code = (rH L - k LP - h_min) * scale, rounded: lut_code_ holds the part
  // that depends on the pixel, the low-pass part is subtracted per pixel.
  for (int i = 0; i < 256; ++i) lut_code_[i] = static_cast<float>((p_.r_h * lut_log_[i] - h_min_) * code_scale_ + 0.5);
  lut_code16_.resize(kBlurMax + 1);
  for (int i = 0; i <= kBlurMax; ++i)
    lut_code16_[i] =
        static_cast<float>((p_.r_h * std::log1p(static_cast<double>(i) / kBlurScale) - h_min_) * code_scale_ + 0.5);
}

void FastHomomorphic::prepare(int width, int height) {
  if (width == width_ && height == height_) return;
  width_ = width;
  height_ = height;
  s_ = fastDownsampleFactor(p_, width, height);
  wl_ = roundUpEven((width + s_ - 1) / s_);
  hl_ = roundUpEven((height + s_ - 1) / s_);
  const int wp = wl_ * s_, hp = hl_ * s_;
  // The reference's index u counts half-cycles over the even-padded width w2;
  // on the coarse grid index ul counts half-cycles over wp = s * wl.
  const double ux = static_cast<double>(roundUpEven(width)) / wp;
  const double vy = static_cast<double>(roundUpEven(height)) / hp;
  gauss_low_.create(hl_, wl_, CV_32F);
  for (int v = 0; v < hl_; ++v)
    for (int u = 0; u < wl_; ++u) {
      const double uu = u * ux, vv = v * vy;
      gauss_low_.at<float>(v, u) = static_cast<float>(std::exp(-p_.c * (uu * uu + vv * vv) / (p_.d0 * p_.d0)));
    }
  // Coefficients with Gaussian gain above 1e-6 along each axis.
  const double u_max = p_.d0 * std::sqrt(std::log(1e6) / p_.c);
  kx_ = std::min(wl_, static_cast<int>(std::ceil(u_max / ux)) + 1);
  ky_ = std::min(hl_, static_cast<int>(std::ceil(u_max / vy)) + 1);
  truncated_ = kx_ <= 64 && ky_ <= 64;
  if (truncated_) {
    auto basis = [](int k, int n, std::vector<float>& m) {
      m.assign(static_cast<size_t>(k) * n, 0.f);
      for (int u = 0; u < k; ++u)
        for (int i = 0; i < n; ++i)
          m[static_cast<size_t>(u) * n + i] =
              static_cast<float>(std::sqrt((u == 0 ? 1.0 : 2.0) / n) * std::cos(M_PI * u * (i + 0.5) / n));
    };
    basis(kx_, wl_, cx_);
    basis(ky_, hl_, cy_);
    cxt_.assign(static_cast<size_t>(wl_) * kx_, 0.f);
    for (int u = 0; u < kx_; ++u)
      for (int i = 0; i < wl_; ++i) cxt_[static_cast<size_t>(i) * kx_ + u] = cx_[static_cast<size_t>(u) * wl_ + i];
    g_trunc_.resize(static_cast<size_t>(ky_) * kx_);
    for (int v = 0; v < ky_; ++v)
      for (int u = 0; u < kx_; ++u) g_trunc_[static_cast<size_t>(v) * kx_ + u] = gauss_low_.at<float>(v, u);
    t1_.resize(static_cast<size_t>(hl_) * kx_);
    f_.resize(static_cast<size_t>(ky_) * kx_);
    t2_.resize(static_cast<size_t>(hl_) * kx_);
  }
  x0_.resize(width);
  wx_.resize(width);
  for (int x = 0; x < width; ++x) {
    // Coarse sample xl sits at the centre of block xl: full-res x = s xl + (s-1)/2.
    const double xl = (x + 0.5) / s_ - 0.5;
    int x0 = static_cast<int>(std::floor(xl));
    double w = xl - x0;
    if (x0 < 0) x0 = 0, w = 0;  // flat extension: the symmetric low-pass has zero slope at the border
    if (x0 > wl_ - 1) x0 = wl_ - 1, w = 0;
    x0_[x] = x0;
    wx_[x] = static_cast<float>(w);
  }
  acc_.assign(wl_, 0.f);
  row_lp_.assign(wl_ + 1, 0.f);
  row_full_.assign(width, 0.f);
  row_la_.assign(width, 0.f);
  wk_.resize(s_);
  for (int k = 0; k < s_; ++k) wk_[k] = (k + 0.5f) / static_cast<float>(s_);
  for (cv::Mat& l : low_) l.create(hl_, wl_, CV_32F);
  row_q_.assign(width, 0);
}

void FastHomomorphic::lowPass(int slot, const cv::Mat& mono8) {
  CV_Assert(mono8.type() == CV_8UC1 && !mono8.empty() && slot >= 0 && slot < kSlots);
  prepare(mono8.cols, mono8.rows);
  cv::Mat& low = low_[slot];
  const int wp = wl_ * s_, hp = hl_ * s_;
  cv::Mat src = mono8;
  if (wp != mono8.cols || hp != mono8.rows)
    cv::copyMakeBorder(mono8, src, 0, hp - mono8.rows, 0, wp - mono8.cols, cv::BORDER_REFLECT);
  // Block means of L = ln(1+I): the mean of the log, not the log of the mean.
  const float inv_area = 1.0f / static_cast<float>(s_ * s_);
  for (int yl = 0; yl < hl_; ++yl) {
    std::fill(acc_.begin(), acc_.end(), 0.f);
    for (int j = 0; j < s_; ++j) {
      const uint8_t* row = src.ptr<uint8_t>(yl * s_ + j);
      for (int xl = 0; xl < wl_; ++xl) {
        float sum = 0.f;
        const uint8_t* p = row + xl * s_;
        for (int i = 0; i < s_; ++i) sum += lut_log_[p[i]];
        acc_[xl] += sum;
      }
    }
    float* out = low.ptr<float>(yl);
    for (int xl = 0; xl < wl_; ++xl) out[xl] = acc_[xl] * inv_area;
  }
  if (truncated_) {
    truncatedLowPass(low);
  } else {
    cv::dct(low, low_dct_);
    low_dct_ = low_dct_.mul(gauss_low_);
    cv::idct(low_dct_, low);
  }
}

void FastHomomorphic::truncatedLowPass(cv::Mat& low) {
  // F = Cy L Cx^T (ky x kx), F *= G, LP = Cy^T F Cx. Every product is
  // written as rows += scalar * row so that the compiler vectorizes it.
  const size_t kx = kx_, wl = wl_;
  std::fill(t1_.begin(), t1_.end(), 0.f);
  for (int y = 0; y < hl_; ++y) {
    const float* l = low.ptr<float>(y);
    float* t = t1_.data() + y * kx;
    for (size_t n = 0; n < wl; ++n) {
      const float a = l[n];
      const float* c = cxt_.data() + n * kx;
      for (size_t u = 0; u < kx; ++u) t[u] += a * c[u];
    }
  }
  std::fill(f_.begin(), f_.end(), 0.f);
  for (int v = 0; v < ky_; ++v) {
    float* f = f_.data() + v * kx;
    for (int y = 0; y < hl_; ++y) {
      const float a = cy_[static_cast<size_t>(v) * hl_ + y];
      const float* t = t1_.data() + y * kx;
      for (size_t u = 0; u < kx; ++u) f[u] += a * t[u];
    }
    const float* g = g_trunc_.data() + v * kx;
    for (size_t u = 0; u < kx; ++u) f[u] *= g[u];
  }
  std::fill(t2_.begin(), t2_.end(), 0.f);
  for (int y = 0; y < hl_; ++y) {
    float* t = t2_.data() + y * kx;
    for (int v = 0; v < ky_; ++v) {
      const float a = cy_[static_cast<size_t>(v) * hl_ + y];
      const float* f = f_.data() + v * kx;
      for (size_t u = 0; u < kx; ++u) t[u] += a * f[u];
    }
  }
  for (int y = 0; y < hl_; ++y) {
    float* l = low.ptr<float>(y);
    std::fill(l, l + wl, 0.f);
    const float* t = t2_.data() + y * kx;
    for (size_t u = 0; u < kx; ++u) {
      const float a = t[u];
      const float* c = cx_.data() + u * wl;
      for (size_t n = 0; n < wl; ++n) l[n] += a * c[n];
    }
  }
}

void FastHomomorphic::lowPassRow(int slot, int y, float gain) {
  const double yl = (y + 0.5) / s_ - 0.5;
  int y0 = static_cast<int>(std::floor(yl));
  float wy = static_cast<float>(yl - y0);
  if (y0 < 0) y0 = 0, wy = 0.f;
  if (y0 > hl_ - 1) y0 = hl_ - 1, wy = 0.f;
  const int y1 = std::min(y0 + 1, hl_ - 1);
  const float* r0 = low_[slot].ptr<float>(y0);
  const float* r1 = low_[slot].ptr<float>(y1);
  for (int xl = 0; xl < wl_; ++xl) row_lp_[xl] = gain * (r0[xl] + wy * (r1[xl] - r0[xl]));
  row_lp_[wl_] = row_lp_[wl_ - 1];
  upsampleRow();
}

void FastHomomorphic::sampleHistogram(int slot, const cv::Mat& img, std::vector<uint32_t>& histogram) {
  CV_Assert(img.type() == CV_8UC1 || img.type() == CV_16UC1);
  if (img.type() == CV_8UC1)
    sampleHistogramT<uint8_t>(slot, img, lut_code_, histogram);
  else
    sampleHistogramT<uint16_t>(slot, img, lut_code16_.data(), histogram);
}

void FastHomomorphic::map(int slot, const cv::Mat& img, const std::vector<uint8_t>& lut, cv::Mat& out8) {
  CV_Assert(img.type() == CV_8UC1 || img.type() == CV_16UC1);
  if (img.type() == CV_8UC1)
    mapT<uint8_t>(slot, img, lut_code_, lut, out8);
  else
    mapT<uint16_t>(slot, img, lut_code16_.data(), lut, out8);
}

template <typename T>
void FastHomomorphic::sampleHistogramT(int slot, const cv::Mat& mono8, const float* lut_code,
                                       std::vector<uint32_t>& histogram) {
  CV_Assert(mono8.cols == width_ && mono8.rows == height_ && slot >= 0 && slot < kSlots);
  if (histogram.size() != static_cast<size_t>(kCodes)) histogram.assign(kCodes, 0);
  const float b = static_cast<float>((p_.r_h - p_.r_l) * code_scale_);
  uint32_t* hist = histogram.data();
  // Percentiles need only a fair sample: every second row and column (a
  // quarter of the pixels) keeps this pass cheap.
  for (int y = 0; y < mono8.rows; y += 2) {
    lowPassRow(slot, y, b);
    const T* in = mono8.ptr<T>(y);
    const float* lp = row_full_.data();
    for (int x = 0; x < mono8.cols; x += 2) {
      int q = static_cast<int>(lut_code[in[x]] - lp[x]);
      q = q < 0 ? 0 : (q > kCodes - 1 ? kCodes - 1 : q);
      ++hist[q];
    }
  }
}

template <typename T>
void FastHomomorphic::mapT(int slot, const cv::Mat& mono8, const float* lut_code, const std::vector<uint8_t>& lut,
                           cv::Mat& out8) {
  CV_Assert(mono8.cols == width_ && mono8.rows == height_ && slot >= 0 && slot < kSlots);
  CV_Assert(lut.size() == static_cast<size_t>(kCodes));
  out8.create(mono8.size(), CV_8UC1);
  const float b = static_cast<float>((p_.r_h - p_.r_l) * code_scale_);
  const uint8_t* t = lut.data();
  const float hi = static_cast<float>(kCodes - 1);
  const int w = mono8.cols;
  for (int y = 0; y < mono8.rows; ++y) {
    lowPassRow(slot, y, b);
    const T* __restrict in = mono8.ptr<T>(y);
    uint8_t* __restrict out = out8.ptr<uint8_t>(y);
    const float* __restrict lp = row_full_.data();
    float* __restrict la = row_la_.data();
    int* __restrict q = row_q_.data();
    // Three loops so that the middle one (no table look-up) vectorizes.
    for (int x = 0; x < w; ++x) la[x] = lut_code[in[x]];
    for (int x = 0; x < w; ++x) {
      float v = la[x] - lp[x];
      v = v < 0.f ? 0.f : v;
      v = v > hi ? hi : v;
      q[x] = static_cast<int>(v);
    }
    for (int x = 0; x < w; ++x) out[x] = t[q[x]];
  }
}

void FastHomomorphic::upsampleRow() {
  // Bilinear interpolation of the coarse row (row_lp_, wl_ + 1 entries, the
  // last one repeated) to full width: x0_/wx_ come from prepare().
  const int w = width_;
  float* out = row_full_.data();
  const float* lp = row_lp_.data();
  if (s_ % 2 == 0 && w == s_ * wl_) {
    // Even s: the pixels between coarse centres j and j+1 are
    // x = s j + s/2 + k, k = 0..s-1, with the weights (k + 0.5) / s of the
    // table wk_; the half blocks at both ends are flat. Vectorizes.
    const int half = s_ / 2;
    for (int x = 0; x < half; ++x) out[x] = lp[0];
    const float* wk = wk_.data();
    for (int j = 0; j + 1 < wl_; ++j) {
      const float base = lp[j], d = lp[j + 1] - lp[j];
      float* o = out + s_ * j + half;
      for (int k = 0; k < s_; ++k) o[k] = base + wk[k] * d;
    }
    for (int x = s_ * (wl_ - 1) + half; x < w; ++x) out[x] = lp[wl_ - 1];
    return;
  }
  for (int x = 0; x < w; ++x) {
    const int x0 = x0_[x];
    out[x] = lp[x0] + wx_[x] * (lp[x0 + 1] - lp[x0]);
  }
}

void FastHomomorphic::logImage(const cv::Mat& mono8, cv::Mat& h) {
  lowPass(0, mono8);
  h.create(mono8.rows, mono8.cols, CV_32F);
  const float rh = static_cast<float>(p_.r_h), k = static_cast<float>(p_.r_h - p_.r_l);
  for (int y = 0; y < mono8.rows; ++y) {
    lowPassRow(0, y, k);
    const uint8_t* in = mono8.ptr<uint8_t>(y);
    float* out = h.ptr<float>(y);
    for (int x = 0; x < mono8.cols; ++x) out[x] = rh * lut_log_[in[x]] - row_full_[x];
  }
}

}  // namespace lmsckf::enhance

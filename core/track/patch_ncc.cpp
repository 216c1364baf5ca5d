#include "track/patch_ncc.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/core/hal/intrin.hpp>

namespace lmsckf::track {

bool samplePatch(const cv::Mat& img, const cv::Point2f& p, int r, float* out) {
  if (!(std::isfinite(p.x) && std::isfinite(p.y))) return false;
  const int x0 = int(std::floor(p.x)), y0 = int(std::floor(p.y));
  if (x0 - r < 0 || y0 - r < 0 || x0 + r + 1 >= img.cols || y0 + r + 1 >= img.rows) return false;
  // One subpixel offset for the whole patch: four fixed weights.
  const float ax = p.x - float(x0), ay = p.y - float(y0);
  const float w00 = (1.f - ax) * (1.f - ay), w01 = ax * (1.f - ay), w10 = (1.f - ax) * ay, w11 = ax * ay;
  const int side = 2 * r + 1;
#if CV_SIMD128
  // Eight pixels at a time, the same products summed in the same order as the
  // scalar loop (bit-identical). A row's rest is one group of four or eight
  // that overlaps the group before it, so that no read goes past pixel
  // x0 + r + 1 (the bounds checked above).
  const cv::v_float32x4 v00 = cv::v_setall_f32(w00), v01 = cv::v_setall_f32(w01), v10 = cv::v_setall_f32(w10),
                        v11 = cv::v_setall_f32(w11);
  const auto toFloat = [](const uint8_t* q, cv::v_float32x4& lo, cv::v_float32x4& hi) {
    cv::v_uint32x4 a, b;
    cv::v_expand(cv::v_load_expand(q), a, b);
    lo = cv::v_cvt_f32(cv::v_reinterpret_as_s32(a));
    hi = cv::v_cvt_f32(cv::v_reinterpret_as_s32(b));
  };
  const auto toFloat4 = [](const uint8_t* q) {
    // Four bytes through memcpy: cv::v_load_expand_q reads them as an int at any
    // address (a misaligned load, undefined behaviour that UBSan reports).
    uint32_t w = 0;
    std::memcpy(&w, q, sizeof w);
    cv::v_uint16x8 lo16, hi16;
    cv::v_expand(cv::v_reinterpret_as_u8(cv::v_setall_u32(w)), lo16, hi16);
    cv::v_uint32x4 lo32, hi32;
    cv::v_expand(lo16, lo32, hi32);
    return cv::v_cvt_f32(cv::v_reinterpret_as_s32(lo32));
  };
  if (side >= 8) {
    for (int dy = -r; dy <= r; ++dy) {
      const uint8_t* r0 = img.ptr<uint8_t>(y0 + dy) + (x0 - r);
      const uint8_t* r1 = img.ptr<uint8_t>(y0 + dy + 1) + (x0 - r);
      float* o = out + (dy + r) * side;
      const auto eight = [&](int k) {
        cv::v_float32x4 a0, a1, b0, b1, c0, c1, d0, d1;
        toFloat(r0 + k, a0, a1);
        toFloat(r0 + k + 1, b0, b1);
        toFloat(r1 + k, c0, c1);
        toFloat(r1 + k + 1, d0, d1);
        cv::v_store(o + k, v00 * a0 + v01 * b0 + v10 * c0 + v11 * d0);
        cv::v_store(o + k + 4, v00 * a1 + v01 * b1 + v10 * c1 + v11 * d1);
      };
      int k = 0;
      for (; k + 8 <= side; k += 8) eight(k);
      if (k < side && side - k <= 4) {
        const int q = side - 4;
        cv::v_store(o + q, v00 * toFloat4(r0 + q) + v01 * toFloat4(r0 + q + 1) + v10 * toFloat4(r1 + q) +
                               v11 * toFloat4(r1 + q + 1));
      } else if (k < side) {
        eight(side - 8);
      }
    }
    return true;
  }
#endif
  for (int dy = -r; dy <= r; ++dy) {
    const uint8_t* r0 = img.ptr<uint8_t>(y0 + dy) + (x0 - r);
    const uint8_t* r1 = img.ptr<uint8_t>(y0 + dy + 1) + (x0 - r);
    float* o = out + (dy + r) * side;
    for (int k = 0; k < side; ++k) o[k] = w00 * r0[k] + w01 * r0[k + 1] + w10 * r1[k] + w11 * r1[k + 1];
  }
  return true;
}

double zncc(const float* a, const float* b, int n, double min_variance) {
  return znccWithVariances(a, b, n, min_variance).zncc;
}

namespace {

/// The ZNCC and variances from the five sums over n value pairs: the one
/// formula of znccWithVariances and ZnccTemplate.
ZnccResult znccFromSums(double sa, double sb, double saa, double sbb, double sab, int n, double min_variance) {
  ZnccResult r;
  const double ma = sa / n, mb = sb / n;
  const double va = saa / n - ma * ma, vb = sbb / n - mb * mb;
  r.var_a = va;
  r.var_b = vb;
  if (!(va >= min_variance && vb >= min_variance)) return r;
  r.zncc = (sab / n - ma * mb) / std::sqrt(va * vb);
  return r;
}

}  // namespace

ZnccResult znccWithVariances(const float* a, const float* b, int n, double min_variance) {
  if (n <= 0) return ZnccResult();
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  int i = 0;
#if CV_SIMD128_64F
  // Lanes (a, b): each sum in the scalar loop's order (bit-identical);
  // x * y lands in both lanes of the third sum.
  cv::v_float64x2 s = cv::v_setzero_f64(), ss = cv::v_setzero_f64(), sxy = cv::v_setzero_f64();
  const auto add = [&](const cv::v_float64x2& p) {
    s += p;
    ss += p * p;
    sxy += p * cv::v_extract<1>(p, p);
  };
  for (; i + 4 <= n; i += 4) {
    cv::v_float32x4 lo, hi;
    cv::v_zip(cv::v_load(a + i), cv::v_load(b + i), lo, hi);
    add(cv::v_cvt_f64(lo));
    add(cv::v_cvt_f64_high(lo));
    add(cv::v_cvt_f64(hi));
    add(cv::v_cvt_f64_high(hi));
  }
  double lanes[2];
  cv::v_store(lanes, s);
  sa = lanes[0], sb = lanes[1];
  cv::v_store(lanes, ss);
  saa = lanes[0], sbb = lanes[1];
  cv::v_store(lanes, sxy);
  sab = lanes[0];
#endif
  for (; i < n; ++i) {
    const double x = a[i], y = b[i];
    sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y;
  }
  return znccFromSums(sa, sb, saa, sbb, sab, n, min_variance);
}

void ZnccTemplate::set(const float* a, int n, double min_variance) {
  n_ = n;
  min_variance_ = min_variance;
  a2_.resize(2 * size_t(std::max(n, 0)));
  sa_ = 0.0;
  saa_ = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = a[i];
    a2_[2 * size_t(i)] = a2_[2 * size_t(i) + 1] = x;
    sa_ += x, saa_ += x * x;
  }
}

void ZnccTemplate::match2(const float* b0, const float* b1, ZnccResult& z0, ZnccResult& z1) const {
  if (n_ <= 0) {
    z0 = z1 = ZnccResult();
    return;
  }
  double sb[2] = {0, 0}, sbb[2] = {0, 0}, sab[2] = {0, 0};
  int i = 0;
#if CV_SIMD128_64F
  // Lanes (b0, b1), each sum in the scalar order (bit-identical to znccWithVariances).
  cv::v_float64x2 s = cv::v_setzero_f64(), ss = cv::v_setzero_f64(), sxy = cv::v_setzero_f64();
  const auto add = [&](const cv::v_float64x2& y, int j) {
    s += y;
    ss += y * y;
    sxy += cv::v_load(a2_.data() + 2 * j) * y;
  };
  for (; i + 4 <= n_; i += 4) {
    cv::v_float32x4 lo, hi;
    cv::v_zip(cv::v_load(b0 + i), cv::v_load(b1 + i), lo, hi);
    add(cv::v_cvt_f64(lo), i);
    add(cv::v_cvt_f64_high(lo), i + 1);
    add(cv::v_cvt_f64(hi), i + 2);
    add(cv::v_cvt_f64_high(hi), i + 3);
  }
  cv::v_store(sb, s);
  cv::v_store(sbb, ss);
  cv::v_store(sab, sxy);
#endif
  const float* b[2] = {b0, b1};
  for (int l = 0; l < 2; ++l)
    for (int j = i; j < n_; ++j) {
      const double x = a2_[2 * size_t(j)], y = b[l][j];
      sb[l] += y, sbb[l] += y * y, sab[l] += x * y;
    }
  z0 = znccFromSums(sa_, sb[0], saa_, sbb[0], sab[0], n_, min_variance_);
  z1 = znccFromSums(sa_, sb[1], saa_, sbb[1], sab[1], n_, min_variance_);
}

double directionalGradientZncc(const float* a, const float* b, int r, double dx, double dy, float* ga, float* gb,
                               double min_variance) {
  if (r < 2) return 0.0;
  const int side = 2 * r + 1, inner = 2 * r - 1;
  const float hx = float(0.5 * dx), hy = float(0.5 * dy);
  for (int y = 1; y <= inner; ++y)
    for (int x = 1; x <= inner; ++x) {
      const int i = y * side + x, o = (y - 1) * inner + (x - 1);
      ga[o] = hx * (a[i + 1] - a[i - 1]) + hy * (a[i + side] - a[i - side]);
      gb[o] = hx * (b[i + 1] - b[i - 1]) + hy * (b[i + side] - b[i - side]);
    }
  return znccWithVariances(ga, gb, inner * inner, min_variance).zncc;
}

double patchVariance(const float* v, int n) {
  if (n <= 0) return 0.0;
  double s = 0, ss = 0;
  for (int i = 0; i < n; ++i) s += v[i], ss += double(v[i]) * v[i];
  const double mean = s / n;
  return ss / n - mean * mean;
}

double bilinearNoiseGain(const cv::Point2f& p) {
  const double ax = double(p.x) - std::floor(double(p.x)), ay = double(p.y) - std::floor(double(p.y));
  return ((1.0 - ax) * (1.0 - ax) + ax * ax) * ((1.0 - ay) * (1.0 - ay) + ay * ay);
}

double patchNoiseVar(double image_noise_var, const cv::Point2f& p, double patch_noise_var) {
  return std::max(image_noise_var * bilinearNoiseGain(p), patch_noise_var);
}

double noiseVarianceFromZncc(const ZnccResult& z) {
  if (!(z.var_a > 0.0 && z.var_b > 0.0)) return 0.0;
  if (z.zncc <= 0.0) return std::min(z.var_a, z.var_b);
  // rho^2 = (1 - n a)(1 - n b), a = 1/var_a, b = 1/var_b: the smaller root.
  const double a = 1.0 / z.var_a, b = 1.0 / z.var_b, rho2 = std::min(z.zncc * z.zncc, 1.0);
  const double disc = (a - b) * (a - b) + 4.0 * a * b * rho2;
  return std::max(0.0, ((a + b) - std::sqrt(disc)) / (2.0 * a * b));
}

bool znccAccepts(const ZnccResult& z, double threshold, double noise_var_a, double noise_var_b, double min_factor) {
  if (!(z.var_a > 0.0 && z.var_b > 0.0)) return false;
  const double keep_a = std::max(0.0, 1.0 - noise_var_a / z.var_a);
  const double keep_b = std::max(0.0, 1.0 - noise_var_b / z.var_b);
  const double factor = std::max(std::sqrt(keep_a * keep_b), min_factor);
  return z.zncc >= threshold * std::min(factor, 1.0);
}

bool ZnccGate::accepts(const float* a, const float* b, int n, double threshold, double noise_var_a,
                       double noise_var_b) const {
  const ZnccResult z = znccWithVariances(a, b, n);
  if (!noise_aware) return z.zncc >= threshold;
  return znccAccepts(z, threshold, noise_var_a, noise_var_b, min_factor);
}

}  // namespace lmsckf::track

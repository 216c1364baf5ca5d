#pragma once
// Homomorphic filtering in the DCT domain (paper Sec. 3.1, eqs. (1)-(6)):
//   L = ln(1 + I)                          (eq. 2; the +1 keeps black pixels finite)
//   F = DCT(L)                             (eq. 3, orthonormal DCT-II of the whole image)
//   F' = H(u,v) F,  H = (rH - rL)(1 - exp(-c D^2 / D0^2)) + rL      (eq. 4)
//   h = IDCT(F')                           (eq. 5)
//   g = exp(h) - 1                         (eq. 6, inverse of the log above)
// D is the distance from the DCT origin in coefficient-index units of the
// (even-padded) image: D^2 = u^2 + v^2, u = 0..W-1, v = 0..H-1. Index u is a
// cosine of u/2 periods across the width, so D0 is a cut-off in "half-cycles
// per image" and the filter scales with the image (the same D0 means the same
// relative cut-off at any resolution).
//
// Because H = rL * G + rH * (1 - G) with the Gaussian G = exp(-c D^2/D0^2),
//   h = rH * L - (rH - rL) * LP(L),   LP = IDCT(G .* DCT(L)),
// and LP is very smooth: in pixels it is a Gaussian blur with symmetric
// (half-sample, BORDER_REFLECT) boundaries and sigma_x = sqrt(2c) W / (pi D0),
// sigma_y = sqrt(2c) H / (pi D0). The fast path (FastHomomorphic) computes LP
// on a grid `s` times coarser (block means of L, small DCT with the same
// Gaussian, bilinear upsampling) and never transforms the full image.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "enhance/enhance_config.h"

namespace lmsckf::enhance {

/// H(u,v) of eq. (4); u, v in DCT index units.
double homomorphicGain(const HomomorphicParams& p, double u, double v);

/// Reference (literal) path: returns h = IDCT(H .* DCT(ln(1+I))) as CV_64F, same
/// size as `mono8` (CV_8UC1). Odd sizes are padded by one mirrored row/column
/// (cv::dct needs even sizes) and cropped back.
cv::Mat homomorphicReferenceLog(const cv::Mat& mono8, const HomomorphicParams& p);

/// Equivalent blur sigmas (pixels) of the Gaussian low-pass part, for a W x H image.
cv::Point2d lowPassSigmaPx(const HomomorphicParams& p, int width, int height);

/// The grid factor the fast path uses for a W x H image (fast_downsample, or chosen from D0).
int fastDownsampleFactor(const HomomorphicParams& p, int width, int height);

/// Fast path. Computes h = rH*L - (rH-rL)*LP(L) with the low-pass part at low
/// resolution, as 16-bit codes on a fixed log-domain grid (codeToLog), in
/// three steps so that the two images of a pair share one tone curve:
///   1. lowPass(slot, img)          block means of L, small DCT, Gaussian, IDCT
///   2. sampleHistogram(slot, img)  codes of every second row and column -> histogram
///   3. map(slot, img, lut, out8)   out8 = lut[code] at every pixel (lut from the pooled histogram)
/// `slot` (0 or 1) keeps the low-pass part of each camera between the steps.
/// Steps 2 and 3 also take a CV_16UC1 image holding kBlurScale x grey
/// (noise_suppression.h: the denoised pair of Mode::kNoiseAware); step 1 then
/// gets the unblurred mono8 (the low-pass part is far wider than the blur).
/// Reuses its buffers between calls; not thread-safe.
class FastHomomorphic {
 public:
  static constexpr int kCodes = 16384;  ///< size of the log-domain code grid (and of histograms and LUTs)
  static constexpr int kSlots = 2;      ///< one per camera of a pair

  /// Copies `p`; the per-size tables are built on the first image of each size.
  explicit FastHomomorphic(const HomomorphicParams& p);

  /// Step 1 on a non-empty CV_8UC1 image (CV_Assert otherwise); steps 2 and 3 then need images of this size.
  void lowPass(int slot, const cv::Mat& mono8);
  /// Step 2: adds the codes of `img` (CV_8UC1 or CV_16UC1) to `histogram` (resized to kCodes
  /// and zeroed when of another size, so one histogram pools both images).
  void sampleHistogram(int slot, const cv::Mat& img, std::vector<uint32_t>& histogram);
  /// Step 3: out8 (CV_8UC1, reallocated as needed) = lut[code]; `lut` has kCodes entries (buildCodeLut).
  void map(int slot, const cv::Mat& img, const std::vector<uint8_t>& lut, cv::Mat& out8);

  /// h in floating point (no quantization), CV_32F; for tests and analysis (uses slot 0).
  void logImage(const cv::Mat& mono8, cv::Mat& h);

  /// The log-domain value a code stands for.
  double codeToLog(int code) const { return h_min_ + code / code_scale_; }
  /// Inverse of codeToLog (not rounded).
  double logToCode(double h) const { return (h - h_min_) * code_scale_; }
  const HomomorphicParams& params() const { return p_; }  ///< the copy taken at construction

 private:
  void prepare(int width, int height);
  /// row_full_ = the low-pass part of row y, scaled to code units.
  void lowPassRow(int slot, int y, float gain);
  void upsampleRow();
  void truncatedLowPass(cv::Mat& low);
  template <typename T>
  void sampleHistogramT(int slot, const cv::Mat& img, const float* lut_code, std::vector<uint32_t>& histogram);
  template <typename T>
  void mapT(int slot, const cv::Mat& img, const float* lut_code, const std::vector<uint8_t>& lut, cv::Mat& out8);

  HomomorphicParams p_;
  float lut_log_[256];
  float lut_code_[256];            ///< rH L(v) in code units, offset and rounding folded in
  std::vector<float> lut_code16_;  ///< the same for v / kBlurScale (16-bit input)
  double h_min_ = 0, code_scale_ = 1;
  // Per-size tables.
  int width_ = 0, height_ = 0, s_ = 1, wl_ = 0, hl_ = 0;
  cv::Mat gauss_low_;  ///< Gaussian gain on the low-res DCT grid (CV_32F)
  std::vector<int> x0_;
  std::vector<float> wx_, wk_;
  cv::Mat low_[kSlots];  ///< LP of each slot at low resolution
  cv::Mat low_dct_;
  // Truncated separable DCT (only the kx_ x ky_ coefficients the Gaussian
  // leaves above 1e-6; avoids cv::dct, whose thread pool costs more than
  // the transform at this size): cx_ kx_ x wl_, cy_ ky_ x hl_ basis rows.
  int kx_ = 0, ky_ = 0;
  bool truncated_ = false;
  std::vector<float> cx_, cxt_, cy_, g_trunc_, t1_, f_, t2_;
  std::vector<float> acc_, row_lp_, row_full_, row_la_;
  std::vector<int> row_q_;
};

}  // namespace lmsckf::enhance

#pragma once
// Noise suppression for the noise-aware enhancement (Mode::kNoiseAware): a
// Gaussian blur of a mono8 image into 16-bit fixed point (value = 16 x grey),
// so that the blurred dark frame keeps its sub-grey-level precision (a dark
// frame spans ~10 grey levels; rounding the blur back to 8 bits would leave
// the enhancer quantization steps to amplify instead of noise).
//
// Why a blur before the filter: the homomorphic filter's low-pass part is a
// Gaussian of sigma ~50-80 px (homomorphic_filter.h) that a blur of 1-2 px
// does not change, so blurring the input multiplies H of eq. (4) by the blur's
// transfer function exp(-2 pi^2 s^2 f^2) only at the highest frequencies,
// where a noisy dark frame holds mostly noise: a fixed Wiener-like roll-off of
// the high-emphasis branch, with its width s chosen from the measured SNR.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace lmsckf::enhance {

/// Fixed-point scale of the blurred images (value = kBlurScale x grey level).
constexpr int kBlurScale = 16;
/// Largest value of a fixed-point image: the 16-bit tables of the homomorphic filter (FastHomomorphic) cover
/// [0, 256 x kBlurScale).
constexpr int kBlurMax = 256 * kBlurScale - 1;

/// Blur that a white noise of `sigma_log` needs to fall to `target` (2D
/// Gaussian blur of sigma s divides white noise by 2 sqrt(pi) s); 0 when it is
/// below min_sigma_px, capped at max_sigma_px.
double denoiseSigmaPx(double sigma_log, double target, double min_sigma_px, double max_sigma_px);

/// Separable Gaussian blur (integer weights summing to 16 per axis, taps that
/// round to 0 dropped, radius at most 6; BORDER_REFLECT_101) of a CV_8UC1 image
/// into CV_16UC1 holding kBlurScale x the blurred value, rounded. sigma_px in (0, 4].
/// Reuses its buffers; not thread-safe.
class FixedPointBlur {
 public:
  /// Blurs a non-empty CV_8UC1 image (wider and taller than the kernel radius) into out16 (reallocated as
  /// needed); CV_Assert on bad input.
  void apply(const cv::Mat& mono8, double sigma_px, cv::Mat& out16);
  /// Factor by which this blur divides white noise (||B||_2 of the integer
  /// kernel, ~1 / (2 sqrt(pi) sigma)); 1 for sigma_px <= 0.
  double noiseGain(double sigma_px);

 private:
  void setKernel(double sigma_px);
  double sigma_ = -1;
  std::vector<int> w_;  ///< 2 r + 1 weights, sum 16
  std::vector<uint8_t> row_pad_;
  cv::Mat horiz_;  ///< CV_16U, 16 x grey
};

/// Standard deviation of the row and column offsets BandingRemoval found (grey levels).
struct BandingStats {
  double row_sigma = 0.0;     ///< row offsets (per-frame row noise)
  double column_sigma = 0.0;  ///< column offsets (column fixed pattern)
};

/// Removes row and column banding from a CV_16UC1 fixed-point image (kBlurScale x grey) in place. Row noise and
/// the column fixed pattern of a CMOS sensor (EMVA 1288 row noise, column DSNU) are constant along a row or a
/// column: a denoising blur of a few pixels leaves them nearly whole while it divides white noise by ~10, and the
/// high-emphasis filter + CLAHE then lift them into stripes whose crossings are corners with no counterpart in
/// the other camera. noiseSigmaGrey's second differences cannot see them either. A row's offset is the mean, over
/// sampled columns, of each pixel's deviation from a local quadratic fit of its column over +-window_px (a smooth
/// scene passes the fit; the offset of one row does not), clipped so that a scene edge across part
/// of the row does not become an offset of the whole row; likewise for columns. Both are subtracted (clamped at 0),
/// shrunk by the Wiener factor their estimation noise (noise_grey^2 / samples) leaves, so that a sensor without
/// banding is left nearly as it is. noise_grey: the white noise of img16 in grey levels; deviations are clipped to
/// +-clip_factor x noise_grey; results are clamped to [0, kBlurMax]. Images smaller than 2 window_px + 1 are left as
/// they are. window_px >= 1,
/// noise_grey > 0, clip_factor > 0; CV_Assert otherwise. Reuses its buffers; not thread-safe.
class BandingRemoval {
 public:
  /// Returns the banding found (the offsets' standard deviation less their estimation noise).
  BandingStats apply(cv::Mat& img16, int window_px, double noise_grey, double clip_factor);

 private:
  std::vector<double> line_, ref_, prefix_, row_sum_, col_sum_, columns_;
  std::vector<int> row_off_, col_off_;
};

}  // namespace lmsckf::enhance

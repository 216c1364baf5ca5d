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

}  // namespace lmsckf::enhance

#pragma once
// Evaluation of the enhancement methods against a bright reference of the
// same scene (paper Tables 1 and 2, plus a check that the corners are real):
//  - FAST corner count (cv::FAST, non-max suppression, stated threshold),
//  - "real" corners: those that also exist, within `match_radius_px`, among
//    the FAST corners of the bright reference frame (corner counts alone
//    reward noise: a noisy dark frame stretched by CLAHE is full of corners),
//  - MSE / PSNR / SSIM of the method's output against the reference.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "enhance/enhance_config.h"

namespace lmsckf::enhance {

/// One method's output and scores on one frame.
struct MethodResult {
  std::string method;                  ///< original, clahe, homomorphic, combined, noise_aware, combined_reference
  cv::Mat image;                       ///< the method's output (8-bit)
  int corners = 0;                     ///< FAST corners of the output (inside the mask)
  int real_corners = 0;                ///< of those, within match_radius_px of a reference corner
  double mse = 0, psnr = 0, ssim = 0;  ///< against the reference (grey levels^2, dB, [-1, 1])
  double noise_sigma = 0;              ///< lmsckf::noiseSigmaGrey of the output (step 2)
  /// real_corners / corners (0 without corners).
  double realShare() const { return corners ? static_cast<double>(real_corners) / corners : 0.0; }
};

/// How evaluateMethods scores the outputs.
struct EvaluationOptions {
  int fast_threshold = 20;  ///< cv::FAST threshold, grey levels
  double match_radius_px = 2.0;
  bool with_reference_path = true;  ///< also run the literal DCT pipeline (slow)
  cv::Mat valid_mask;               ///< CV_8UC1, nonzero = use; empty = whole image
};

/// Runs original / clahe / homomorphic / combined (fast) / noise_aware [/ combined_reference] on `dark`
/// (CV_8UC1) and scores them against `reference` (CV_8UC1, same size).
std::vector<MethodResult> evaluateMethods(const cv::Mat& dark, const cv::Mat& reference, const EnhanceConfig& cfg,
                                          const EvaluationOptions& opt);

/// FAST corners (non-max suppressed, pixel positions) of a CV_8UC1 image inside `mask` (CV_8UC1, nonzero = use;
/// empty = everywhere); `threshold` in grey levels.
std::vector<cv::Point> fastCorners(const cv::Mat& mono8, int threshold, const cv::Mat& mask = {});

}  // namespace lmsckf::enhance

#pragma once
// The paper's Table 1/2 evaluation over a set of frames (lmsckf_enhance --eval):
// preparing each dark frame against its bright reference (border crop, masked
// areas), running every method on it (evaluateMethods), and the summary over
// the set, including the issue-14 checks against the original and CLAHE alone.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "enhance/enhancement_evaluation.h"

namespace lmsckf::enhance {

/// One dark frame ready for evaluateMethods.
struct EvaluationFrame {
  std::string name;         ///< names the frame in errors and tables
  cv::Mat dark, reference;  ///< CV_8UC1, same size
  cv::Mat mask;             ///< CV_8UC1, nonzero = evaluated
  double mean_grey = 0.0;   ///< of `dark` (after the crop)
};

/// Crops `crop` pixels on every side; with `ignore` (CV_8UC1, nonzero = bad, e.g.
/// memorial's pure-blue border; empty = none) dilated by 4 px cut out of the mask.
/// Throws InputError(name, ...) when the sizes differ or the crop leaves nothing.
EvaluationFrame prepareEvaluationFrame(const std::string& name, const cv::Mat& dark, const cv::Mat& reference, int crop,
                                       const cv::Mat& ignore = {});

/// All methods' results on one frame.
struct FrameEvaluation {
  EvaluationFrame frame;
  std::vector<MethodResult> methods;  ///< methods[0] is "original"
};

/// evaluateMethods on one prepared frame (opt.valid_mask is taken from the frame).
FrameEvaluation evaluateFrame(const EvaluationFrame& frame, const EnhanceConfig& cfg, EvaluationOptions opt);

/// One method over a set of frames.
struct MethodSummary {
  std::string method;
  int frames = 0;                ///< frames averaged
  double mean_corner_ratio = 0;  ///< corners / the original's (original: at least 1)
  double mean_real_share = 0, mean_psnr = 0, mean_ssim = 0, mean_noise_sigma = 0;
  int ssim_above_original = 0;   ///< frames with a higher SSIM than the original
  int ssim_at_least_clahe = 0;   ///< frames with SSIM >= CLAHE alone's
  int share_at_least_clahe = 0;  ///< frames with a real share >= CLAHE alone's
};

/// Per method, in the order of the first frame's methods. Frames of different
/// method lists are an error (InputError).
std::vector<MethodSummary> summarize(const std::vector<FrameEvaluation>& frames);

/// Where an 8-bit output's range goes (diagnosis of low-contrast outputs that
/// FAST at a fixed threshold cannot use), inside `mask` (empty = everywhere).
struct HistogramSummary {
  double mean = 0, stddev = 0;                     ///< grey levels
  int p1 = 0, p10 = 0, p50 = 0, p90 = 0, p99 = 0;  ///< percentiles, grey levels
  double share_at_0 = 0, share_at_255 = 0;         ///< fractions of the pixels at 0 and at 255
  int levels = 0;                                  ///< grey levels used
};
/// The summary of a CV_8UC1 image (InputError otherwise); all zeros when the mask selects no pixel.
HistogramSummary histogramSummary(const cv::Mat& mono8, const cv::Mat& mask = {});

}  // namespace lmsckf::enhance

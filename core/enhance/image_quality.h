#pragma once
// Full-reference image-quality metrics (paper Table 2): MSE, PSNR, SSIM.
// SSIM follows Wang et al.'s reference implementation ssim.m (2004/2009):
// 11x11 Gaussian window sigma 1.5 (fspecial, normalized), K1 0.01, K2 0.03,
// L 255, statistics over the 'valid' part only, mean of the SSIM map, and the
// automatic pre-downsampling by f = max(1, round(min(H,W)/256)) with an f x f
// box filter (imfilter 'symmetric') and taking every f-th sample. The
// downsampling can be switched off: the TID2013 golden values shipped in
// ../shared/data/iqa_golden_tid2013 were computed without it (their notes say
// so, and our test reproduces them only that way).
#include <opencv2/core.hpp>

namespace lmsckf::enhance {

/// Mean of squared differences over all elements (all channels); same size and type required (InputError
/// otherwise, also for empty images).
double meanSquaredError(const cv::Mat& a, const cv::Mat& b);
/// 10 log10(peak^2 / MSE); +infinity for identical images.
double psnr(const cv::Mat& a, const cv::Mat& b, double peak = 255.0);

/// Options of ssim(); the defaults are ssim.m's.
struct SsimOptions {
  bool auto_downsample = true;  ///< ssim.m's f = max(1, round(min(H,W)/256))
  double k1 = 0.01, k2 = 0.03, dynamic_range = 255.0;
};
/// Mean SSIM of single-channel images (8-bit or floating point, same size and type, at least 11x11 after
/// downsampling); InputError otherwise.
double ssim(const cv::Mat& a, const cv::Mat& b, const SsimOptions& opt = {});

/// MATLAB rgb2gray for 8-bit BGR input (OpenCV channel order):
/// round(0.298936021293775 R + 0.587043074451121 G + 0.114020904255103 B).
/// InputError unless the input is CV_8UC3.
cv::Mat rgbToGrayMatlab(const cv::Mat& bgr8);

}  // namespace lmsckf::enhance

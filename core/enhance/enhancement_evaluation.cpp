#include "enhance/enhancement_evaluation.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/image_noise.h"
#include "enhance/image_quality.h"
#include "enhance/stereo_enhancer.h"

namespace lmsckf::enhance {

std::vector<cv::Point> fastCorners(const cv::Mat& mono8, int threshold, const cv::Mat& mask) {
  requireMono8(mono8, "fastCorners");
  std::vector<cv::KeyPoint> kps;
  cv::FAST(mono8, kps, threshold, true);
  std::vector<cv::Point> pts;
  pts.reserve(kps.size());
  for (const cv::KeyPoint& k : kps) {
    const cv::Point p(cvRound(k.pt.x), cvRound(k.pt.y));
    if (!mask.empty() && mask.at<uint8_t>(p) == 0) continue;
    pts.push_back(p);
  }
  return pts;
}

std::vector<MethodResult> evaluateMethods(const cv::Mat& dark, const cv::Mat& reference, const EnhanceConfig& cfg,
                                          const EvaluationOptions& opt) {
  requireMono8(dark, "evaluateMethods: input");
  requireMono8(reference, "evaluateMethods: reference");
  if (dark.size() != reference.size()) throw InputError("evaluateMethods", "input and reference differ in size");

  // Disc of radius r around every reference corner: a corner of a method is
  // real when it falls on one.
  cv::Mat near_ref = cv::Mat::zeros(reference.size(), CV_8UC1);
  const int r = static_cast<int>(opt.match_radius_px);
  for (const cv::Point& p : fastCorners(reference, opt.fast_threshold, opt.valid_mask))
    cv::circle(near_ref, p, r, cv::Scalar(255), cv::FILLED);

  std::vector<MethodResult> out;
  auto add = [&](const std::string& name, const cv::Mat& img) {
    MethodResult m;
    m.method = name;
    m.image = img;
    const std::vector<cv::Point> pts = fastCorners(img, opt.fast_threshold, opt.valid_mask);
    m.corners = static_cast<int>(pts.size());
    for (const cv::Point& p : pts) m.real_corners += near_ref.at<uint8_t>(p) ? 1 : 0;
    m.mse = meanSquaredError(img, reference);
    m.psnr = psnr(img, reference);
    m.ssim = ssim(img, reference);
    m.noise_sigma = noiseSigmaGrey(img, 2);
    out.push_back(m);
  };
  add("original", dark);
  for (Mode mode : {Mode::kClahe, Mode::kHomomorphic, Mode::kCombined, Mode::kNoiseAware}) {
    EnhanceConfig c = cfg;
    c.mode = mode;
    StereoEnhancer e(c);
    add(mode == Mode::kCombined ? "combined" : toString(mode), e.processImage(dark));
  }
  if (opt.with_reference_path) add("combined_reference", referenceEnhance(dark, cfg, true));
  return out;
}

}  // namespace lmsckf::enhance

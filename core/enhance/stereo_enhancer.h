#pragma once
// The enhancement stage: one StereoImages in, one StereoImages out (same
// stamp), with per-call statistics. Transport-free: the DDS component
// (components/stereo_enhancer) and the tools call this class.
//
// Stereo consistency: both images of a pair get the same global tone curve
// (the homomorphic output is stretched with percentiles of the two images
// pooled) and the same CLAHE tile curves (tile histograms pooled, see
// stereo_clahe.h). A pair with identical content gives identical output.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/types.h"
#include "enhance/enhance_config.h"
#include "enhance/homomorphic_filter.h"
#include "enhance/stereo_clahe.h"
#include "enhance/tone_mapping.h"

namespace lmsckf::enhance {

struct EnhanceStats {
  Mode requested = Mode::kAuto;
  Mode applied = Mode::kBypass;  ///< what was actually done (kAuto resolves to kCombined or kBypass)
  double mean_grey = 0.0;        ///< pooled mean grey of the input pair (computed in kAuto only)
  bool dark = false;             ///< kAuto's hysteresis state after this pair
  Stretch stretch;               ///< 8-bit mapping used (homomorphic modes)
  double time_ms = 0.0;          ///< wall time of process()
};

/// Throws InputError(name, ...) unless `img` is a non-empty CV_8UC1 image.
void requireMono8(const cv::Mat& img, const std::string& name);

class StereoEnhancer {
 public:
  explicit StereoEnhancer(const EnhanceConfig& cfg);

  /// Enhances cam0 and (when present) cam1. Throws InputError naming the
  /// image for empty images, other types than CV_8UC1, or cam1 of another
  /// size than cam0. The output images are never overwritten by a later call
  /// while the caller still holds them (their buffers are reused only once
  /// released); in bypass they are the input images themselves.
  StereoImages process(const StereoImages& in);
  /// One image (as a pair without cam1).
  cv::Mat processImage(const cv::Mat& mono8);

  const EnhanceStats& lastStats() const { return stats_; }
  const EnhanceConfig& config() const { return cfg_; }
  /// Forgets kAuto's state (back to "bright").
  void reset() { dark_ = false; }

 private:
  void runHomomorphicFast(const cv::Mat* in, cv::Mat* out, int n);
  void runHomomorphicReference(const cv::Mat* in, cv::Mat* out, int n);
  double pooledMean(const cv::Mat* in, int n) const;
  cv::Mat outputBuffer(int i, cv::Size size);

  EnhanceConfig cfg_;
  FastHomomorphic fast_;
  StereoClahe clahe_;
  bool dark_ = false;
  EnhanceStats stats_;
  std::vector<uint32_t> hist_;
  std::vector<uint8_t> code_lut_;
  cv::Mat homo8_[2];
  cv::Mat out_pool_[2];  ///< output buffers, reused when the caller no longer holds them
};

/// The literal single-image pipeline of the paper, for tests and evaluation:
/// homomorphicReferenceLog -> exp-1 -> percentile stretch -> cv::createCLAHE.
/// `with_clahe` false stops after the stretch.
cv::Mat referenceEnhance(const cv::Mat& mono8, const EnhanceConfig& cfg, bool with_clahe = true);

}  // namespace lmsckf::enhance

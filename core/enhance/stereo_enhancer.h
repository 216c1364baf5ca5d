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
#include "enhance/noise_suppression.h"
#include "enhance/stereo_clahe.h"
#include "enhance/tone_mapping.h"

namespace lmsckf::enhance {

/// Why Mode::kNoiseAware did or did not enhance a pair.
enum class Decision {
  kModeFixed,  ///< another mode than kNoiseAware: no decision taken
  kNotDark,    ///< pooled mean grey above the auto: hysteresis -> bypass
  kNoSignal,   ///< SNR below noise_aware.decision.min_snr -> bypass
  kEnhanced,   ///< enhanced
  kTooNoisy,   ///< output noise above noise_aware.decision.max_output_noise -> input passed through
};
/// "mode_fixed", "not_dark", "no_signal", "enhanced", "too_noisy".
const char* toString(Decision d);

/// Per-pair statistics (for the tracker and the status topic). Noise levels are
/// the larger of the two cameras', in grey levels, measured with
/// lmsckf::noiseSigmaGrey (step noise_aware.noise_step) in every mode.
struct EnhanceStats {
  Mode requested = Mode::kAuto;  ///< the configured mode
  Mode applied = Mode::kBypass;  ///< what was actually done (kAuto resolves to kCombined or kBypass)
  double mean_grey = 0.0;        ///< pooled mean grey of the input pair (kAuto and kNoiseAware)
  bool dark = false;             ///< the hysteresis state after this pair (kAuto and kNoiseAware)
  Stretch stretch;               ///< 8-bit mapping used (homomorphic modes)
  double time_ms = 0.0;          ///< wall time of process()
  bool enhanced = false;         ///< the output differs from the input (not bypassed)
  Decision decision = Decision::kModeFixed;
  double noise_sigma_in = 0.0;  ///< input noise
  /// Output noise as noiseSigmaGrey reads it (what the tracker's noise gate sees;
  /// it reads little of the correlated noise a denoising blur leaves).
  double noise_sigma_out = 0.0;
  /// kNoiseAware: predicted standard deviation of the noise after the blur and the
  /// homomorphic stage at the pooled median grey (before CLAHE).
  double homomorphic_noise = 0.0;
  /// kNoiseAware: clip_limit x homomorphic_noise, the bound on the output noise
  /// (CLAHE's steepest curve has a slope of about the clip limit).
  double output_noise_bound = 0.0;
  double snr = 0.0;               ///< kNoiseAware: sqrt(max(var - sigma^2, 0)) / sigma of the pooled grey values
  double denoise_sigma_px = 0.0;  ///< kNoiseAware: blur applied before the filter (0 = none)
  /// kNoiseAware: row / column banding removed before the filter (grey levels, the larger of the two images).
  BandingStats banding;
  double clip_limit = 0.0;  ///< CLAHE clip limit used (0 = no CLAHE)
  /// kNoiseAware: weight of the enhanced image in the output, (1 - blend) x raw + blend x enhanced
  /// (noise_aware.decision.transition_frames; 0 = raw, 1 = enhanced).
  double blend = 0.0;
};

/// Throws InputError(name, ...) unless `img` is a non-empty CV_8UC1 image.
void requireMono8(const cv::Mat& img, const std::string& name);

/// Copies its config; keeps kAuto's hysteresis state and reusable buffers between calls, so one instance serves
/// one stream and is not thread-safe.
class StereoEnhancer {
 public:
  /// Throws ConfigError when `cfg` fails EnhanceConfig::validate().
  explicit StereoEnhancer(const EnhanceConfig& cfg);

  /// Enhances cam0 and (when present) cam1. Throws InputError naming the
  /// image for empty images, other types than CV_8UC1, or cam1 of another
  /// size than cam0, and for a cam0 smaller than max(16, 2 x tiles) pixels per side. The output images are never
  /// overwritten by a later call
  /// while the caller still holds them (their buffers are reused only once
  /// released); in bypass they are the input images themselves.
  StereoImages process(const StereoImages& in);
  /// One image (as a pair without cam1).
  cv::Mat processImage(const cv::Mat& mono8);

  /// Statistics of the last process() call.
  const EnhanceStats& lastStats() const { return stats_; }
  const EnhanceConfig& config() const { return cfg_; }
  /// Forgets the hysteresis and cross-fade state (back to "bright", raw output).
  void reset() {
    dark_ = false;
    blend_ = 0.0;
  }

 private:
  void runHomomorphicFast(const cv::Mat* in, cv::Mat* out, int n, const cv::Mat* mapped = nullptr);
  /// Mode::kNoiseAware on src -> dst; returns false when the pair is to be passed through. With
  /// `compute_always` dst gets the enhanced pair also when the decision is not_dark (a fade-out).
  bool runNoiseAware(const cv::Mat* src, cv::Mat* dst, int n, bool compute_always);
  /// The cross-fade after runNoiseAware (dst holds the enhanced pair when blend_ > 0); false: pass through.
  bool crossFade(const cv::Mat* src, cv::Mat* dst, int n, bool enhanced);
  /// d(8-bit homomorphic output)/d(input grey) at the pooled median (after runHomomorphicFast).
  double homomorphicNoiseGain() const;
  void poolStats(const cv::Mat* in, int n);
  double noiseOf(const cv::Mat* img, int n) const;
  void runHomomorphicReference(const cv::Mat* in, cv::Mat* out, int n);
  cv::Mat outputBuffer(int i, cv::Size size);

  EnhanceConfig cfg_;
  FastHomomorphic fast_;
  StereoClahe clahe_;
  FixedPointBlur blur_;
  BandingRemoval banding_;
  cv::Mat blur16_[2];
  double pooled_var_ = 0.0, pooled_median_ = 0.0;
  bool dark_ = false;
  double blend_ = 0.0;  ///< kNoiseAware cross-fade weight of the enhanced image
  EnhanceStats stats_;
  std::vector<uint32_t> hist_;
  std::vector<uint8_t> code_lut_;
  cv::Mat homo8_[2];
  cv::Mat out_pool_[2];  ///< output buffers, reused when the caller no longer holds them
};

/// The literal single-image pipeline of the paper, for tests and evaluation:
/// homomorphicReferenceLog -> exp-1 -> percentile stretch -> cv::createCLAHE.
/// `with_clahe` false stops after the stretch. Returns a new CV_8UC1 image; mono8 must be a non-empty CV_8UC1
/// (CV_Assert).
cv::Mat referenceEnhance(const cv::Mat& mono8, const EnhanceConfig& cfg, bool with_clahe = true);

}  // namespace lmsckf::enhance

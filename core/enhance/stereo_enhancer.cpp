#include "enhance/stereo_enhancer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/image_noise.h"

namespace lmsckf::enhance {

void requireMono8(const cv::Mat& img, const std::string& name) {
  if (img.empty()) throw InputError(name, "empty image");
  if (img.type() != CV_8UC1)
    throw InputError(name, "expected a mono8 (CV_8UC1) image, got type " + cv::typeToString(img.type()) + " with " +
                               std::to_string(img.channels()) + " channel(s)");
}

StereoEnhancer::StereoEnhancer(const EnhanceConfig& cfg) : cfg_(cfg), fast_(cfg.homomorphic), clahe_(cfg.clahe) {
  cfg_.validate();
}

const char* toString(Decision d) {
  switch (d) {
    case Decision::kModeFixed:
      return "mode_fixed";
    case Decision::kNotDark:
      return "not_dark";
    case Decision::kNoSignal:
      return "no_signal";
    case Decision::kEnhanced:
      return "enhanced";
    case Decision::kTooNoisy:
      return "too_noisy";
  }
  return "?";
}

void StereoEnhancer::poolStats(const cv::Mat* in, int n) {
  const int step = cfg_.auto_mode.sample_step;
  uint64_t hist[256] = {0};
  for (int i = 0; i < n; ++i)
    for (int y = step / 2; y < in[i].rows; y += step) {
      const uint8_t* row = in[i].ptr<uint8_t>(y);
      for (int x = step / 2; x < in[i].cols; x += step) ++hist[row[x]];
    }
  uint64_t count = 0, sum = 0, sum2 = 0;
  for (uint64_t v = 0; v < 256; ++v) count += hist[v], sum += v * hist[v], sum2 += v * v * hist[v];
  if (count == 0) {
    stats_.mean_grey = pooled_var_ = pooled_median_ = 0.0;
    return;
  }
  const double c = static_cast<double>(count);
  stats_.mean_grey = static_cast<double>(sum) / c;
  pooled_var_ = std::max(0.0, static_cast<double>(sum2) / c - stats_.mean_grey * stats_.mean_grey);
  uint64_t below = 0;
  int med = 0;
  while (med < 255 && (below + hist[med]) * 2 <= count) below += hist[med++];
  pooled_median_ = med;
}

double StereoEnhancer::noiseOf(const cv::Mat* img, int n) const {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s = std::max(s, noiseSigmaGrey(img[i], cfg_.noise_aware.noise_step));
  return s;
}

void StereoEnhancer::runHomomorphicFast(const cv::Mat* in, cv::Mat* out, int n, const cv::Mat* mapped) {
  // `mapped` (the denoised 16-bit pair) replaces `in` in the per-pixel steps;
  // the low-pass part comes from `in` either way.
  const cv::Mat* px = mapped ? mapped : in;
  hist_.assign(FastHomomorphic::kCodes, 0);
  for (int i = 0; i < n; ++i) {
    fast_.lowPass(i, in[i]);
    fast_.sampleHistogram(i, px[i], hist_);
  }
  // One tone curve from the pooled histogram of both images.
  const HomomorphicParams& p = cfg_.homomorphic;
  stats_.stretch = stretchFromCodes(hist_, fast_, p.stretch_low_pct, p.stretch_high_pct, p.median_target);
  buildCodeLut(fast_, stats_.stretch, code_lut_);
  for (int i = 0; i < n; ++i) fast_.map(i, px[i], code_lut_, out[i]);
}

double StereoEnhancer::homomorphicNoiseGain() const {
  const uint64_t total = std::accumulate(hist_.begin(), hist_.end(), uint64_t{0});
  if (total == 0) return 0.0;
  uint64_t below = 0;
  int med = 0;
  const int last = FastHomomorphic::kCodes - 1;
  while (med < last && (below + hist_[med]) * 2 <= total) below += hist_[med++];
  const int d = 64;  // ~0.05 in h: the scale of the noise, not of one code
  const int lo = std::max(med - d, 0), hi = std::min(med + d, last);
  const double grey_per_code = static_cast<double>(code_lut_[hi] - code_lut_[lo]) / std::max(hi - lo, 1);
  const double code_per_h = fast_.logToCode(1.0) - fast_.logToCode(0.0);
  return grey_per_code * code_per_h * cfg_.homomorphic.r_h / (1.0 + pooled_median_);
}

bool StereoEnhancer::runNoiseAware(const cv::Mat* src, cv::Mat* dst, int n, bool compute_always) {
  const NoiseAwareParams& p = cfg_.noise_aware;
  const double sigma = std::max(stats_.noise_sigma_in, 1e-6);
  stats_.snr = std::sqrt(std::max(pooled_var_ - sigma * sigma, 0.0)) / sigma;
  stats_.decision = !dark_                            ? Decision::kNotDark
                    : stats_.snr < p.decision.min_snr ? Decision::kNoSignal
                                                      : Decision::kEnhanced;
  // A fade-out (the light came back) still needs the enhanced pair; a pair without signal is cut at once.
  if (stats_.decision != Decision::kEnhanced && !(compute_always && stats_.decision == Decision::kNotDark))
    return false;
  // Noise in the log domain at the median grey: the slope of ln(1 + I) is 1 / (1 + I).
  const double sigma_log = stats_.noise_sigma_in / (1.0 + pooled_median_);
  stats_.denoise_sigma_px =
      denoiseSigmaPx(sigma_log, p.denoise.target_log_noise, p.denoise.min_sigma_px, p.denoise.max_sigma_px);
  const bool destripe = p.destripe.window_px > 0;
  // The white noise left after the blur: deviations beyond a few times it are scene, not banding.
  const double white_grey = std::max(stats_.noise_sigma_in * blur_.noiseGain(stats_.denoise_sigma_px), 0.1);
  if (stats_.denoise_sigma_px > 0 || destripe) {
    for (int i = 0; i < n; ++i) {
      if (stats_.denoise_sigma_px > 0)
        blur_.apply(src[i], stats_.denoise_sigma_px, blur16_[i]);
      else
        src[i].convertTo(blur16_[i], CV_16U, kBlurScale);
      if (destripe) {
        const BandingStats b =
            banding_.apply(blur16_[i], p.destripe.window_px, white_grey, p.destripe.clip_noise_factor);
        stats_.banding.row_sigma = std::max(stats_.banding.row_sigma, b.row_sigma);
        stats_.banding.column_sigma = std::max(stats_.banding.column_sigma, b.column_sigma);
      }
    }
    runHomomorphicFast(src, homo8_, n, blur16_);
  } else {
    runHomomorphicFast(src, homo8_, n);
  }
  // Noise after the blur and the homomorphic mapping, predicted at the pooled
  // median (the estimator cannot read a blurred, correlated noise): white noise
  // x ||B||_2 through the blur, x rH / (1 + I) into h, x the slope of the 8-bit
  // table around the median code.
  stats_.homomorphic_noise = stats_.noise_sigma_in * blur_.noiseGain(stats_.denoise_sigma_px) * homomorphicNoiseGain();
  stats_.clip_limit = std::clamp(p.clip.output_noise_target / std::max(stats_.homomorphic_noise, 1e-6), p.clip.min_clip,
                                 cfg_.clahe.clip_limit);
  clahe_.apply(homo8_, dst, n, stats_.clip_limit);
  stats_.noise_sigma_out = noiseOf(dst, n);
  // CLAHE's steepest tile curve has a slope of about the clip limit.
  stats_.output_noise_bound = stats_.clip_limit * stats_.homomorphic_noise;
  if (p.decision.max_output_noise > 0 && stats_.output_noise_bound > p.decision.max_output_noise) {
    stats_.decision = Decision::kTooNoisy;
    return false;
  }
  return stats_.decision == Decision::kEnhanced;
}

bool StereoEnhancer::crossFade(const cv::Mat* src, cv::Mat* dst, int n, bool enhanced) {
  const int frames = cfg_.noise_aware.decision.transition_frames;
  if (frames <= 0)
    blend_ = enhanced ? 1.0 : 0.0;
  else if (enhanced)
    blend_ = std::min(1.0, blend_ + 1.0 / frames);
  else if (stats_.decision == Decision::kNotDark)
    blend_ = std::max(0.0, blend_ - 1.0 / frames);
  else
    blend_ = 0.0;  // no signal, or too noisy: nothing of it is worth showing
  stats_.blend = blend_;
  if (blend_ <= 0.0) return false;
  if (blend_ < 1.0) {
    for (int i = 0; i < n; ++i) cv::addWeighted(src[i], 1.0 - blend_, dst[i], blend_, 0.0, dst[i]);
    stats_.noise_sigma_out = noiseOf(dst, n);
  }
  return true;
}

void StereoEnhancer::runHomomorphicReference(const cv::Mat* in, cv::Mat* out, int n) {
  std::vector<cv::Mat> g(n);
  for (int i = 0; i < n; ++i) {
    g[i] = homomorphicReferenceLog(in[i], cfg_.homomorphic);
    cv::exp(g[i], g[i]);
    g[i] -= 1.0;  // eq. (6)
  }
  const HomomorphicParams& p = cfg_.homomorphic;
  stats_.stretch = percentileStretch(g, p.stretch_low_pct, p.stretch_high_pct, p.median_target);
  for (int i = 0; i < n; ++i) out[i] = applyStretch(g[i], stats_.stretch);
}

StereoImages StereoEnhancer::process(const StereoImages& in) {
  const auto t0 = std::chrono::steady_clock::now();
  requireMono8(in.cam0, "cam0");
  const int n = in.hasCam1() ? 2 : 1;
  if (n == 2) {
    requireMono8(in.cam1, "cam1");
    if (in.cam1.size() != in.cam0.size())
      throw InputError("cam1", "size " + std::to_string(in.cam1.cols) + "x" + std::to_string(in.cam1.rows) +
                                   " differs from cam0's " + std::to_string(in.cam0.cols) + "x" +
                                   std::to_string(in.cam0.rows));
  }
  const int min_w = std::max(16, 2 * cfg_.clahe.tiles_x), min_h = std::max(16, 2 * cfg_.clahe.tiles_y);
  if (in.cam0.cols < min_w || in.cam0.rows < min_h)
    throw InputError("cam0", "image too small (" + std::to_string(in.cam0.cols) + "x" + std::to_string(in.cam0.rows) +
                                 "), need at least " + std::to_string(min_w) + "x" + std::to_string(min_h));
  const cv::Mat src[2] = {in.cam0, in.cam1};

  stats_ = EnhanceStats{};
  stats_.requested = cfg_.mode;
  Mode mode = cfg_.mode;
  stats_.noise_sigma_in = noiseOf(src, n);
  if (mode == Mode::kAuto || mode == Mode::kNoiseAware) {
    poolStats(src, n);
    if (dark_ && stats_.mean_grey > cfg_.auto_mode.dark_leave_mean) dark_ = false;
    if (!dark_ && stats_.mean_grey < cfg_.auto_mode.dark_enter_mean) dark_ = true;
    if (mode == Mode::kAuto) mode = dark_ ? Mode::kCombined : Mode::kBypass;
  }
  stats_.dark = dark_;
  stats_.applied = mode;

  StereoImages out;
  out.t_ns = in.t_ns;
  cv::Mat dst[2];
  if (mode != Mode::kBypass)
    for (int i = 0; i < n; ++i) dst[i] = outputBuffer(i, in.cam0.size());
  switch (mode) {
    case Mode::kBypass:
      dst[0] = in.cam0;
      dst[1] = in.cam1;
      break;
    case Mode::kClahe:
      clahe_.apply(src, dst, n);
      stats_.clip_limit = cfg_.clahe.clip_limit;
      break;
    case Mode::kHomomorphic:
      runHomomorphicFast(src, dst, n);
      break;
    case Mode::kCombined:
      runHomomorphicFast(src, homo8_, n);
      clahe_.apply(homo8_, dst, n);
      stats_.clip_limit = cfg_.clahe.clip_limit;
      break;
    case Mode::kReference:
      runHomomorphicReference(src, homo8_, n);
      clahe_.apply(homo8_, dst, n);
      stats_.clip_limit = cfg_.clahe.clip_limit;
      break;
    case Mode::kNoiseAware:
      if (!crossFade(src, dst, n, runNoiseAware(src, dst, n, /*compute_always=*/blend_ > 0.0))) {
        dst[0] = in.cam0;
        dst[1] = in.cam1;
        stats_.applied = Mode::kBypass;
        stats_.clip_limit = 0.0;
      }
      break;
    case Mode::kAuto:
      break;  // resolved above
  }
  stats_.enhanced = stats_.applied != Mode::kBypass;
  if (!stats_.enhanced) {
    stats_.noise_sigma_out = stats_.noise_sigma_in;
  } else if (mode != Mode::kNoiseAware) {
    stats_.noise_sigma_out = noiseOf(dst, n);
  }
  out.cam0 = dst[0];
  if (n == 2) out.cam1 = dst[1];
  stats_.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

cv::Mat StereoEnhancer::outputBuffer(int i, cv::Size size) {
  // Reuse the buffer handed out last time once the caller has let go of it
  // (reference count back to 1): fresh 360 KB allocations cost page faults
  // that, measured here, took as long as the whole CLAHE.
  cv::Mat& b = out_pool_[i];
  if (b.empty() || b.size() != size || b.type() != CV_8UC1 || b.u == nullptr || b.u->refcount != 1)
    b = cv::Mat(size, CV_8UC1);
  return b;
}

cv::Mat StereoEnhancer::processImage(const cv::Mat& mono8) {
  StereoImages in;
  in.cam0 = mono8;
  return process(in).cam0;
}

cv::Mat referenceEnhance(const cv::Mat& mono8, const EnhanceConfig& cfg, bool with_clahe) {
  requireMono8(mono8, "referenceEnhance");
  cv::Mat g = homomorphicReferenceLog(mono8, cfg.homomorphic);
  cv::exp(g, g);
  g -= 1.0;
  const HomomorphicParams& p = cfg.homomorphic;
  const Stretch s = percentileStretch({g}, p.stretch_low_pct, p.stretch_high_pct, p.median_target);
  cv::Mat out8 = applyStretch(g, s);
  if (!with_clahe) return out8;
  cv::Ptr<cv::CLAHE> clahe = cv::createCLAHE(cfg.clahe.clip_limit, cv::Size(cfg.clahe.tiles_x, cfg.clahe.tiles_y));
  cv::Mat out;
  clahe->apply(out8, out);
  return out;
}

}  // namespace lmsckf::enhance

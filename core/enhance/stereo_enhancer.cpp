#include "enhance/stereo_enhancer.h"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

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

double StereoEnhancer::pooledMean(const cv::Mat* in, int n) const {
  const int step = cfg_.auto_mode.sample_step;
  uint64_t sum = 0, count = 0;
  for (int i = 0; i < n; ++i)
    for (int y = step / 2; y < in[i].rows; y += step) {
      const uint8_t* row = in[i].ptr<uint8_t>(y);
      for (int x = step / 2; x < in[i].cols; x += step) sum += row[x];
      count += static_cast<uint64_t>((in[i].cols - step / 2 + step - 1) / step);
    }
  return count ? static_cast<double>(sum) / static_cast<double>(count) : 0.0;
}

void StereoEnhancer::runHomomorphicFast(const cv::Mat* in, cv::Mat* out, int n) {
  hist_.assign(FastHomomorphic::kCodes, 0);
  for (int i = 0; i < n; ++i) {
    fast_.lowPass(i, in[i]);
    fast_.sampleHistogram(i, in[i], hist_);
  }
  // One tone curve from the pooled histogram of both images.
  const HomomorphicParams& p = cfg_.homomorphic;
  stats_.stretch = stretchFromCodes(hist_, fast_, p.stretch_low_pct, p.stretch_high_pct, p.median_target);
  buildCodeLut(fast_, stats_.stretch, code_lut_);
  for (int i = 0; i < n; ++i) fast_.map(i, in[i], code_lut_, out[i]);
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
  if (mode == Mode::kAuto) {
    stats_.mean_grey = pooledMean(src, n);
    if (dark_ && stats_.mean_grey > cfg_.auto_mode.dark_leave_mean) dark_ = false;
    if (!dark_ && stats_.mean_grey < cfg_.auto_mode.dark_enter_mean) dark_ = true;
    mode = dark_ ? Mode::kCombined : Mode::kBypass;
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
      break;
    case Mode::kHomomorphic:
      runHomomorphicFast(src, dst, n);
      break;
    case Mode::kCombined:
      runHomomorphicFast(src, homo8_, n);
      clahe_.apply(homo8_, dst, n);
      break;
    case Mode::kReference:
      runHomomorphicReference(src, homo8_, n);
      clahe_.apply(homo8_, dst, n);
      break;
    case Mode::kAuto:
      break;  // resolved above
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

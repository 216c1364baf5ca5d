#include "enhance/evaluation_table.h"

#include <algorithm>
#include <map>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "enhance/stereo_enhancer.h"

namespace lmsckf::enhance {

EvaluationFrame prepareEvaluationFrame(const std::string& name, const cv::Mat& dark, const cv::Mat& reference, int crop,
                                       const cv::Mat& ignore) {
  requireMono8(dark, name);
  requireMono8(reference, name + " (reference)");
  if (dark.size() != reference.size()) throw InputError(name, "size differs from the reference");
  if (crop < 0 || 2 * crop + 16 > std::min(dark.cols, dark.rows))
    throw InputError(name, "crop " + std::to_string(crop) + " leaves too little of the image");
  EvaluationFrame f;
  f.name = name;
  cv::Mat mask(dark.size(), CV_8UC1, cv::Scalar(255));
  if (!ignore.empty()) {
    if (ignore.size() != dark.size() || ignore.type() != CV_8UC1)
      throw InputError(name, "ignore mask must be CV_8UC1 of the image's size");
    cv::Mat b;
    cv::dilate(ignore, b, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)));
    mask.setTo(0, b);
  }
  const cv::Rect r(crop, crop, dark.cols - 2 * crop, dark.rows - 2 * crop);
  f.dark = dark(r).clone();
  f.reference = reference(r).clone();
  f.mask = mask(r).clone();
  f.mean_grey = cv::mean(f.dark)[0];
  return f;
}

FrameEvaluation evaluateFrame(const EvaluationFrame& frame, const EnhanceConfig& cfg, EvaluationOptions opt) {
  opt.valid_mask = frame.mask;
  FrameEvaluation e;
  e.frame = frame;
  e.methods = evaluateMethods(frame.dark, frame.reference, cfg, opt);
  return e;
}

std::vector<MethodSummary> summarize(const std::vector<FrameEvaluation>& frames) {
  std::vector<MethodSummary> out;
  if (frames.empty()) return out;
  for (const MethodResult& m : frames[0].methods) {
    MethodSummary s;
    s.method = m.method;
    out.push_back(s);
  }
  auto find = [](const std::vector<MethodResult>& v, const std::string& name) -> const MethodResult* {
    for (const MethodResult& m : v)
      if (m.method == name) return &m;
    return nullptr;
  };
  for (const FrameEvaluation& f : frames) {
    if (f.methods.size() != out.size()) throw InputError(f.frame.name, "evaluated with another list of methods");
    const MethodResult& orig = f.methods[0];
    const MethodResult* clahe = find(f.methods, "clahe");
    for (size_t i = 0; i < out.size(); ++i) {
      const MethodResult& m = f.methods[i];
      if (m.method != out[i].method) throw InputError(f.frame.name, "evaluated with another list of methods");
      MethodSummary& s = out[i];
      ++s.frames;
      s.mean_corner_ratio += static_cast<double>(m.corners) / std::max(1, orig.corners);
      s.mean_real_share += m.realShare();
      s.mean_psnr += m.psnr;
      s.mean_ssim += m.ssim;
      s.mean_noise_sigma += m.noise_sigma;
      s.ssim_above_original += m.ssim > orig.ssim ? 1 : 0;
      if (clahe) {
        s.ssim_at_least_clahe += m.ssim >= clahe->ssim ? 1 : 0;
        s.share_at_least_clahe += m.realShare() >= clahe->realShare() ? 1 : 0;
      }
    }
  }
  for (MethodSummary& s : out) {
    const double n = s.frames;
    s.mean_corner_ratio /= n;
    s.mean_real_share /= n;
    s.mean_psnr /= n;
    s.mean_ssim /= n;
    s.mean_noise_sigma /= n;
  }
  return out;
}

HistogramSummary histogramSummary(const cv::Mat& mono8, const cv::Mat& mask) {
  requireMono8(mono8, "histogramSummary");
  int hist[256] = {0};
  int n = 0;
  for (int y = 0; y < mono8.rows; ++y)
    for (int x = 0; x < mono8.cols; ++x)
      if (mask.empty() || mask.at<uint8_t>(y, x)) ++hist[mono8.at<uint8_t>(y, x)], ++n;
  HistogramSummary h;
  if (n == 0) return h;
  auto pct = [&](double p) {
    const int rank = static_cast<int>(p / 100.0 * (n - 1));
    int cum = 0;
    for (int v = 0; v < 256; ++v)
      if ((cum += hist[v]) > rank) return v;
    return 255;
  };
  for (int v = 0; v < 256; ++v) h.levels += hist[v] > 0;
  cv::Scalar m, sd;
  cv::meanStdDev(mono8, m, sd, mask);
  h.mean = m[0];
  h.stddev = sd[0];
  h.p1 = pct(1);
  h.p10 = pct(10);
  h.p50 = pct(50);
  h.p90 = pct(90);
  h.p99 = pct(99);
  h.share_at_0 = static_cast<double>(hist[0]) / n;
  h.share_at_255 = static_cast<double>(hist[255]) / n;
  return h;
}

}  // namespace lmsckf::enhance

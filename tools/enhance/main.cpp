// lmsckf_enhance: runs the low-light stereo enhancer on image files or
// folders, and evaluates the methods against a bright reference (paper
// Tables 1 and 2). See docs/enhance.md for the measured tables and commands.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/error.h"
#include "enhance/enhance_config.h"
#include "enhance/enhancement_evaluation.h"
#include "enhance/image_quality.h"
#include "enhance/stereo_enhancer.h"

namespace fs = std::filesystem;
using namespace lmsckf;
using namespace lmsckf::enhance;

namespace {

void usage() {
  std::cerr << "usage:\n"
               "  lmsckf_enhance --in FILE|DIR --out FILE|DIR [--in1 DIR --out1 DIR] [--config FILE] [--mode M]\n"
               "                 [--d0 X] [--darken GAIN,SIGMA[,SEED]] [--timing]\n"
               "  lmsckf_enhance --eval --in FILE|DIR [--in ...] [--ref FILE] [--config FILE] [--d0 X]\n"
               "                 [--median-target M] [--fast-threshold T] [--crop N] [--mask-blue] [--darken "
               "GAIN,SIGMA[,SEED]]\n"
               "                 [--no-reference-path] [--side-by-side PNG] [--sbs-width W] [--stats]\n"
               "modes: reference | fast | combined | homomorphic | clahe | bypass | auto\n"
               "  --in1/--out1    right-camera folder (pairs matched by file name, enhanced together)\n"
               "  --median-target M  override homomorphic.median_target (0 = linear stretch only)\n"
               "  --darken g,s    synthetic low light: out = round(g * I + N(0, s^2)), clamped (seed default 1)\n"
               "  --timing        print CPU time per call and, for --mode auto, the time combined would take\n"
               "  --eval          Table 1 (FAST corners, real share) and Table 2 (MSE/PSNR/SSIM vs --ref) rows;\n"
               "                  without --ref the undarkened input is the reference (needs --darken)\n"
               "  --crop N        drop N pixels on every side before evaluating (memorial's blue border)\n"
               "  --mask-blue     ignore corners within 4 px of pure-blue pixels (memorial)\n"
               "  --stats         also print each method's output histogram (percentiles, clipped share, levels used)\n"
               "                  and the homomorphic stage's 8-bit mapping\n";
}

double threadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

bool isImageFile(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".pgm" || e == ".tif" || e == ".tiff";
}

std::vector<fs::path> listImages(const std::string& path) {
  std::vector<fs::path> out;
  if (fs::is_directory(path)) {
    for (const auto& e : fs::directory_iterator(path))
      if (e.is_regular_file() && isImageFile(e.path())) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    if (out.empty()) throw InputError(path, "folder contains no image files");
  } else {
    if (!fs::exists(path)) throw InputError(path, "no such file or folder");
    out.push_back(path);
  }
  return out;
}

/// Colour images become grey the way MATLAB's rgb2gray does; blue mask from colour.
cv::Mat readGrey(const fs::path& p, cv::Mat* blue_mask = nullptr) {
  cv::Mat img = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
  if (img.empty()) throw InputError(p.string(), "cannot decode image");
  if (img.depth() != CV_8U)
    throw InputError(p.string(), "only 8-bit images are supported, got " + cv::typeToString(img.type()));
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  if (blue_mask) {
    *blue_mask = cv::Mat::zeros(img.size(), CV_8UC1);
    if (img.channels() == 3) cv::inRange(img, cv::Scalar(200, 0, 0), cv::Scalar(255, 60, 60), *blue_mask);
  }
  if (img.channels() == 3) return rgbToGrayMatlab(img);
  if (img.channels() != 1) throw InputError(p.string(), "unsupported channel count");
  return img;
}

struct Darken {
  bool on = false;
  double gain = 1, sigma = 0;
  unsigned seed = 1;
};

cv::Mat darken(const cv::Mat& mono8, const Darken& d, unsigned salt) {
  if (!d.on) return mono8;
  std::mt19937 rng(d.seed * 7919u + salt);
  std::normal_distribution<double> noise(0.0, d.sigma);
  cv::Mat out(mono8.size(), CV_8UC1);
  for (int y = 0; y < mono8.rows; ++y)
    for (int x = 0; x < mono8.cols; ++x) {
      const double v = d.gain * mono8.at<uint8_t>(y, x) + (d.sigma > 0 ? noise(rng) : 0.0);
      out.at<uint8_t>(y, x) = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  return out;
}

Darken parseDarken(const std::string& s) {
  Darken d;
  d.on = true;
  std::stringstream ss(s);
  std::string item;
  std::vector<double> v;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  if (v.size() < 2 || v.size() > 3) throw InputError("--darken", "expects GAIN,SIGMA[,SEED]");
  d.gain = v[0];
  d.sigma = v[1];
  if (v.size() == 3) d.seed = static_cast<unsigned>(v[2]);
  return d;
}

void writeImage(const fs::path& p, const cv::Mat& img) {
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  if (!cv::imwrite(p.string(), img)) throw InputError(p.string(), "cannot write image");
}

struct Args {
  std::vector<std::string> in;
  std::string in1, out, out1, config, mode, ref, side_by_side;
  double d0 = -1, median_target = -1;
  int fast_threshold = 20, crop = 0, sbs_width = 376;
  bool eval = false, timing = false, mask_blue = false, reference_path = true, stats = false;
  Darken dark;
};

int runProcess(const Args& a, const EnhanceConfig& cfg) {
  if (a.in.size() != 1) throw InputError("--in", "give exactly one --in for processing");
  const std::vector<fs::path> left = listImages(a.in[0]);
  const bool folder = fs::is_directory(a.in[0]);
  const bool stereo = !a.in1.empty();
  StereoEnhancer enhancer(cfg);
  EnhanceConfig combined_cfg = cfg;
  combined_cfg.mode = Mode::kCombined;
  StereoEnhancer combined(combined_cfg);
  std::map<std::string, int> applied;
  std::vector<double> cpu_ms, cpu_combined_ms;
  for (size_t i = 0; i < left.size(); ++i) {
    StereoImages in;
    in.t_ns = static_cast<int64_t>(i);
    in.cam0 = darken(readGrey(left[i]), a.dark, static_cast<unsigned>(2 * i));
    if (stereo) {
      const fs::path right = fs::path(a.in1) / left[i].filename();
      if (!fs::exists(right)) {
        std::cerr << "lmsckf_enhance: " << right << " missing, left image processed alone\n";
      } else {
        in.cam1 = darken(readGrey(right), a.dark, static_cast<unsigned>(2 * i + 1));
      }
    }
    const double t0 = threadCpuMs();
    const StereoImages out = enhancer.process(in);
    cpu_ms.push_back(threadCpuMs() - t0);
    ++applied[toString(enhancer.lastStats().applied)];
    if (a.timing && cfg.mode == Mode::kAuto) {
      const double t1 = threadCpuMs();
      combined.process(in);
      cpu_combined_ms.push_back(threadCpuMs() - t1);
    }
    if (!a.out.empty()) writeImage(folder ? fs::path(a.out) / left[i].filename() : fs::path(a.out), out.cam0);
    if (stereo && !a.out1.empty() && out.hasCam1()) writeImage(fs::path(a.out1) / left[i].filename(), out.cam1);
  }
  if (a.timing) {
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v.empty() ? 0.0 : v[v.size() / 2];
    };
    double total = 0;
    for (double t : cpu_ms) total += t;
    std::printf("frames: %zu (%s), mode %s, applied:", left.size(), stereo ? "stereo pairs" : "single images",
                toString(cfg.mode));
    for (const auto& kv : applied) std::printf(" %s=%d", kv.first.c_str(), kv.second);
    std::printf("\nCPU per call: median %.3f ms, total %.1f ms\n", median(cpu_ms), total);
    if (!cpu_combined_ms.empty()) {
      double tc = 0;
      for (double t : cpu_combined_ms) tc += t;
      std::printf("combined on the same frames: median %.3f ms, total %.1f ms -> auto saves %.1f %% of it\n",
                  median(cpu_combined_ms), tc, 100.0 * (1.0 - total / tc));
    }
  }
  return 0;
}

cv::Mat hconcatLabelled(const std::vector<cv::Mat>& imgs, const std::vector<std::string>& labels, int width) {
  std::vector<cv::Mat> tiles;
  for (size_t i = 0; i < imgs.size(); ++i) {
    cv::Mat t;
    const double s = static_cast<double>(width) / imgs[i].cols;
    cv::resize(imgs[i], t, cv::Size(), s, s, cv::INTER_AREA);
    cv::cvtColor(t, t, cv::COLOR_GRAY2BGR);
    cv::rectangle(t, cv::Rect(0, 0, t.cols, 22), cv::Scalar(0, 0, 0), cv::FILLED);
    cv::putText(t, labels[i], cv::Point(4, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
    tiles.push_back(t);
    if (i + 1 < imgs.size()) tiles.push_back(cv::Mat(t.rows, 2, CV_8UC3, cv::Scalar(255, 255, 255)));
  }
  cv::Mat out;
  cv::hconcat(tiles, out);
  return out;
}

/// Histogram summary of one 8-bit image inside `mask`: where the output range goes (diagnosis of
/// low-contrast outputs that FAST at a fixed threshold cannot use).
void printHistogramStats(const std::string& name, const std::string& method, const cv::Mat& img, const cv::Mat& mask) {
  int hist[256] = {0};
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (mask.at<uint8_t>(y, x)) ++hist[img.at<uint8_t>(y, x)], ++n;
  auto pct = [&](double p) {
    const int rank = static_cast<int>(p / 100.0 * (n - 1));
    int cum = 0;
    for (int v = 0; v < 256; ++v)
      if ((cum += hist[v]) > rank) return v;
    return 255;
  };
  int levels = 0;
  for (int v = 0; v < 256; ++v) levels += hist[v] > 0;
  cv::Scalar m, sd;
  cv::meanStdDev(img, m, sd, mask);
  std::printf("| %s | %s | %.1f | %.1f | %d / %d / %d / %d / %d | %.3f | %.3f | %d |\n", name.c_str(), method.c_str(),
              m[0], sd[0], pct(1), pct(10), pct(50), pct(90), pct(99), static_cast<double>(hist[0]) / n,
              static_cast<double>(hist[255]) / n, levels);
}

int runEval(const Args& a, const EnhanceConfig& cfg) {
  if (a.in.empty()) throw InputError("--in", "--eval needs at least one --in");
  if (a.ref.empty() && !a.dark.on) throw InputError("--ref", "--eval needs --ref (or --darken: reference = input)");
  cv::Mat ref_blue;
  cv::Mat ref_fixed;
  if (!a.ref.empty()) ref_fixed = readGrey(a.ref, &ref_blue);
  EvaluationOptions opt;
  opt.fast_threshold = a.fast_threshold;
  opt.with_reference_path = a.reference_path;
  std::printf(
      "FAST threshold %d (non-max suppression), real = within %.0f px of a FAST corner of the reference; "
      "D0 %.3g, rH %.3g, rL %.3g, c %.3g, stretch %.2f-%.2f %%, median target %.3g, CLAHE clip %.3g grid %dx%d\n\n",
      opt.fast_threshold, opt.match_radius_px, cfg.homomorphic.d0, cfg.homomorphic.r_h, cfg.homomorphic.r_l,
      cfg.homomorphic.c, cfg.homomorphic.stretch_low_pct, cfg.homomorphic.stretch_high_pct,
      cfg.homomorphic.median_target, cfg.clahe.clip_limit, cfg.clahe.tiles_x, cfg.clahe.tiles_y);
  std::printf(
      "| input | mean grey | method | FAST corners | x original | real | real share | MSE | PSNR dB | SSIM |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  std::map<std::string, std::vector<double>> ratio, share, ssim_v, psnr_v;
  std::vector<std::string> order;
  bool sbs_done = false;
  unsigned salt = 0;
  for (const std::string& in_arg : a.in) {
    for (const fs::path& p : listImages(in_arg)) {
      cv::Mat blue;
      cv::Mat src = readGrey(p, &blue);
      cv::Mat ref = ref_fixed.empty() ? src : ref_fixed;
      cv::Mat dark = darken(src, a.dark, salt++);
      if (ref.size() != dark.size()) throw InputError(p.string(), "size differs from the reference");
      cv::Mat mask(dark.size(), CV_8UC1, cv::Scalar(255));
      if (a.mask_blue) {
        cv::Mat b = blue.clone();
        if (!ref_blue.empty()) b |= ref_blue;
        cv::dilate(b, b, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(9, 9)));
        mask.setTo(0, b);
      }
      if (a.crop > 0) {
        const cv::Rect r(a.crop, a.crop, dark.cols - 2 * a.crop, dark.rows - 2 * a.crop);
        dark = dark(r).clone();
        ref = ref(r).clone();
        mask = mask(r).clone();
      }
      opt.valid_mask = mask;
      const std::vector<MethodResult> res = evaluateMethods(dark, ref, cfg, opt);
      const double mean = cv::mean(dark)[0];
      const double orig = std::max(1, res[0].corners);
      for (const MethodResult& m : res) {
        std::printf("| %s | %.1f | %s | %d | %.2f | %d | %.3f | %.1f | %.2f | %.3f |\n", p.filename().c_str(), mean,
                    m.method.c_str(), m.corners, m.corners / orig, m.real_corners, m.realShare(), m.mse, m.psnr,
                    m.ssim);
        if (!ratio.count(m.method)) order.push_back(m.method);
        ratio[m.method].push_back(m.corners / orig);
        share[m.method].push_back(m.realShare());
        ssim_v[m.method].push_back(m.ssim);
        psnr_v[m.method].push_back(m.psnr);
      }
      if (a.stats) {
        EnhanceConfig hc = cfg;
        hc.mode = Mode::kHomomorphic;
        StereoEnhancer he(hc);
        he.processImage(dark);
        const Stretch& st = he.lastStats().stretch;
        std::printf(
            "stats %s: homomorphic 8-bit mapping g_lo %.4g, g_hi %.4g (g = exp(h)-1), gamma %.3f\n"
            "| input | method | mean | std | p1 / p10 / p50 / p90 / p99 | share at 0 | share at 255 | levels |\n",
            p.filename().c_str(), st.g_lo, st.g_hi, st.gamma);
        for (const MethodResult& m : res) printHistogramStats(p.filename().string(), m.method, m.image, mask);
      }
      if (!a.side_by_side.empty() && !sbs_done) {
        writeImage(a.side_by_side, hconcatLabelled({res[0].image, res[1].image, res[2].image, res[3].image},
                                                   {"original", "CLAHE", "homomorphic", "combined"}, a.sbs_width));
        sbs_done = true;
      }
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / v.size();
  };
  std::printf(
      "\nsummary over %zu input(s): | method | mean corners x original | mean real share | mean PSNR | mean SSIM |\n",
      ratio.begin()->second.size());
  for (const std::string& m : order)
    std::printf("| %s | %.2f | %.3f | %.2f | %.3f |\n", m.c_str(), mean(ratio[m]), mean(share[m]), mean(psnr_v[m]),
                mean(ssim_v[m]));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string k = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw InputError(k, "needs a value");
        return argv[++i];
      };
      if (k == "--in")
        a.in.push_back(value());
      else if (k == "--in1")
        a.in1 = value();
      else if (k == "--out")
        a.out = value();
      else if (k == "--out1")
        a.out1 = value();
      else if (k == "--config")
        a.config = value();
      else if (k == "--mode")
        a.mode = value();
      else if (k == "--ref")
        a.ref = value();
      else if (k == "--d0")
        a.d0 = std::stod(value());
      else if (k == "--median-target")
        a.median_target = std::stod(value());
      else if (k == "--fast-threshold")
        a.fast_threshold = std::stoi(value());
      else if (k == "--crop")
        a.crop = std::stoi(value());
      else if (k == "--sbs-width")
        a.sbs_width = std::stoi(value());
      else if (k == "--side-by-side")
        a.side_by_side = value();
      else if (k == "--darken")
        a.dark = parseDarken(value());
      else if (k == "--eval")
        a.eval = true;
      else if (k == "--timing")
        a.timing = true;
      else if (k == "--mask-blue")
        a.mask_blue = true;
      else if (k == "--stats")
        a.stats = true;
      else if (k == "--no-reference-path")
        a.reference_path = false;
      else if (k == "-h" || k == "--help") {
        usage();
        return 0;
      } else {
        std::cerr << "lmsckf_enhance: unknown argument " << k << "\n";
        usage();
        return 2;
      }
    }
    if (a.in.empty()) {
      usage();
      return 2;
    }
    EnhanceConfig cfg = a.config.empty() ? EnhanceConfig{} : EnhanceConfig::fromYaml(ConfigNode::loadFile(a.config));
    if (!a.mode.empty()) cfg.mode = parseMode(a.mode);
    if (a.d0 > 0) cfg.homomorphic.d0 = a.d0;
    if (a.median_target >= 0) cfg.homomorphic.median_target = a.median_target;
    cfg.validate("command line");
    return a.eval ? runEval(a, cfg) : runProcess(a, cfg);
  } catch (const std::exception& e) {
    std::cerr << "lmsckf_enhance: " << e.what() << "\n";
    return 1;
  }
}

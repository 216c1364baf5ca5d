// lmsckf_enhance: runs the low-light stereo enhancer on image files or
// folders, and evaluates the methods against a bright reference (paper
// Tables 1 and 2). See docs/enhance.md for the measured tables and commands.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/error.h"
#include "common/statistics.h"
#include "enhance/darkening.h"
#include "enhance/enhance_config.h"
#include "enhance/enhancement_evaluation.h"
#include "enhance/evaluation_table.h"
#include "enhance/image_quality.h"
#include "enhance/stereo_enhancer.h"

namespace fs = std::filesystem;
using namespace lmsckf;
using namespace lmsckf::enhance;

namespace {

void usage() {
  std::cerr << "usage:\n"
               "  lmsckf_enhance --in FILE|DIR --out FILE|DIR [--in1 DIR --out1 DIR] [--config FILE] [--mode M]\n"
               "                 [--d0 X] [--darken GAIN,SIGMA[,SEED[,SHOT]]] [--timing] [--stats-csv FILE]\n"
               "  lmsckf_enhance --eval --in FILE|DIR [--in ...] [--ref FILE] [--config FILE] [--d0 X]\n"
               "                 [--median-target M] [--fast-threshold T] [--crop N] [--mask-blue] [--darken "
               "GAIN,SIGMA[,SEED]]\n"
               "                 [--no-reference-path] [--side-by-side PNG] [--sbs-width W] [--stats]\n"
               "modes: reference | fast | combined | homomorphic | clahe | bypass | auto | noise_aware\n"
               "  --in1/--out1    right-camera folder (pairs matched by file name, enhanced together)\n"
               "  --median-target M  override homomorphic.median_target (0 = linear stretch only)\n"
               "  --darken g,s[,seed[,k]]  simulated dark sensor: out = round(g I + N(0, s^2 + k g I)), clamped\n"
               "                  (read noise s, shot noise k grey levels per electron; seed default 1)\n"
               "  --timing        print CPU time per call and, for --mode auto, the time combined would take\n"
               "  --stats-csv F   one row of the enhancer's statistics per image or pair (decision, mean grey, SNR,\n"
               "                  noise in / out, blur, clip limit)\n"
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

void writeImage(const fs::path& p, const cv::Mat& img) {
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  if (!cv::imwrite(p.string(), img)) throw InputError(p.string(), "cannot write image");
}

struct Args {
  std::vector<std::string> in;
  std::string in1, out, out1, config, mode, ref, side_by_side, stats_csv;
  double d0 = -1, median_target = -1;
  int fast_threshold = 20, crop = 0, sbs_width = 376;
  bool eval = false, timing = false, mask_blue = false, reference_path = true, stats = false;
  bool darken = false;
  DarkeningModel dark;
};

cv::Mat darkenIf(const Args& a, const cv::Mat& mono8, unsigned salt) {
  return a.darken ? darkenImage(mono8, a.dark, darkeningSeed(a.dark, salt)) : mono8;
}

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
  std::ofstream csv;
  if (!a.stats_csv.empty()) {
    csv.open(a.stats_csv);
    if (!csv) throw InputError("--stats-csv", "cannot write " + a.stats_csv);
    csv << "file,applied,decision,mean_grey,dark,snr,noise_sigma_in,noise_sigma_out,denoise_sigma_px,clip_limit,"
           "banding_row_sigma,banding_column_sigma\n";
  }
  for (size_t i = 0; i < left.size(); ++i) {
    StereoImages in;
    in.t_ns = static_cast<int64_t>(i);
    in.cam0 = darkenIf(a, readGrey(left[i]), static_cast<unsigned>(2 * i));
    if (stereo) {
      const fs::path right = fs::path(a.in1) / left[i].filename();
      if (!fs::exists(right)) {
        std::cerr << "lmsckf_enhance: " << right << " missing, left image processed alone\n";
      } else {
        in.cam1 = darkenIf(a, readGrey(right), static_cast<unsigned>(2 * i + 1));
      }
    }
    const double t0 = threadCpuMs();
    const StereoImages out = enhancer.process(in);
    cpu_ms.push_back(threadCpuMs() - t0);
    const EnhanceStats& st = enhancer.lastStats();
    ++applied[toString(st.applied)];
    if (csv.is_open())
      csv << left[i].filename().string() << ',' << toString(st.applied) << ',' << toString(st.decision) << ','
          << st.mean_grey << ',' << (st.dark ? 1 : 0) << ',' << st.snr << ',' << st.noise_sigma_in << ','
          << st.noise_sigma_out << ',' << st.denoise_sigma_px << ',' << st.clip_limit << ',' << st.banding.row_sigma
          << ',' << st.banding.column_sigma << '\n';
    if (a.timing && cfg.mode == Mode::kAuto) {
      const double t1 = threadCpuMs();
      combined.process(in);
      cpu_combined_ms.push_back(threadCpuMs() - t1);
    }
    if (!a.out.empty()) writeImage(folder ? fs::path(a.out) / left[i].filename() : fs::path(a.out), out.cam0);
    if (stereo && !a.out1.empty() && out.hasCam1()) writeImage(fs::path(a.out1) / left[i].filename(), out.cam1);
  }
  if (a.timing) {
    auto median = [](const std::vector<double>& v) { return lmsckf::upperMedian(v).value_or(0.0); };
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

void printHistogramStats(const std::string& name, const std::string& method, const cv::Mat& img, const cv::Mat& mask) {
  const HistogramSummary h = histogramSummary(img, mask);
  std::printf("| %s | %s | %.1f | %.1f | %d / %d / %d / %d / %d | %.3f | %.3f | %d |\n", name.c_str(), method.c_str(),
              h.mean, h.stddev, h.p1, h.p10, h.p50, h.p90, h.p99, h.share_at_0, h.share_at_255, h.levels);
}

int runEval(const Args& a, const EnhanceConfig& cfg) {
  if (a.in.empty()) throw InputError("--in", "--eval needs at least one --in");
  if (a.ref.empty() && !a.darken) throw InputError("--ref", "--eval needs --ref (or --darken: reference = input)");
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
      "| input | mean grey | method | FAST corners | x original | real | real share | MSE | PSNR dB | SSIM | noise "
      "sigma |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<FrameEvaluation> evals;
  bool sbs_done = false;
  unsigned salt = 0;
  for (const std::string& in_arg : a.in) {
    for (const fs::path& p : listImages(in_arg)) {
      cv::Mat blue;
      const cv::Mat src = readGrey(p, &blue);
      const cv::Mat ref = ref_fixed.empty() ? src : ref_fixed;
      cv::Mat ignore;
      if (a.mask_blue) {
        ignore = blue.clone();
        if (!ref_blue.empty() && ref_blue.size() == ignore.size()) ignore |= ref_blue;
      }
      const EvaluationFrame frame =
          prepareEvaluationFrame(p.filename().string(), darkenIf(a, src, salt++), ref, a.crop, ignore);
      evals.push_back(evaluateFrame(frame, cfg, opt));
      const std::vector<MethodResult>& res = evals.back().methods;
      const double orig = std::max(1, res[0].corners);
      for (const MethodResult& m : res)
        std::printf("| %s | %.1f | %s | %d | %.2f | %d | %.3f | %.1f | %.2f | %.3f | %.2f |\n", frame.name.c_str(),
                    frame.mean_grey, m.method.c_str(), m.corners, m.corners / orig, m.real_corners, m.realShare(),
                    m.mse, m.psnr, m.ssim, m.noise_sigma);
      if (a.stats) {
        EnhanceConfig hc = cfg;
        hc.mode = Mode::kHomomorphic;
        StereoEnhancer he(hc);
        he.processImage(frame.dark);
        const Stretch& st = he.lastStats().stretch;
        EnhanceConfig nc = cfg;
        nc.mode = Mode::kNoiseAware;
        StereoEnhancer ne(nc);
        ne.processImage(frame.dark);
        const EnhanceStats& ns = ne.lastStats();
        std::printf(
            "stats %s: homomorphic 8-bit mapping g_lo %.4g, g_hi %.4g (g = exp(h)-1), gamma %.3f; noise_aware: %s, "
            "noise in %.2f out %.2f, snr %.2f, blur %.2f px, homomorphic noise %.2f, clip %.2f, bound %.2f\n"
            "| input | method | mean | std | p1 / p10 / p50 / p90 / p99 | share at 0 | share at 255 | levels |\n",
            frame.name.c_str(), st.g_lo, st.g_hi, st.gamma, toString(ns.decision), ns.noise_sigma_in,
            ns.noise_sigma_out, ns.snr, ns.denoise_sigma_px, ns.homomorphic_noise, ns.clip_limit,
            ns.output_noise_bound);
        for (const MethodResult& m : res) printHistogramStats(frame.name, m.method, m.image, frame.mask);
      }
      if (!a.side_by_side.empty() && !sbs_done) {
        writeImage(a.side_by_side,
                   hconcatLabelled({res[0].image, res[1].image, res[2].image, res[3].image, res[4].image},
                                   {"original", "CLAHE", "homomorphic", "combined", "noise_aware"}, a.sbs_width));
        sbs_done = true;
      }
    }
  }
  const std::vector<MethodSummary> sum = summarize(evals);
  std::printf(
      "\nsummary over %zu input(s): | method | mean corners x original | mean real share | mean PSNR | mean SSIM | "
      "mean noise sigma | SSIM > original | SSIM >= clahe | real share >= clahe |\n",
      evals.size());
  for (const MethodSummary& m : sum)
    std::printf("| %s | %.2f | %.3f | %.2f | %.3f | %.2f | %d/%d | %d/%d | %d/%d |\n", m.method.c_str(),
                m.mean_corner_ratio, m.mean_real_share, m.mean_psnr, m.mean_ssim, m.mean_noise_sigma,
                m.ssim_above_original, m.frames, m.ssim_at_least_clahe, m.frames, m.share_at_least_clahe, m.frames);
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
      else if (k == "--darken") {
        a.dark = parseDarkening(value());
        a.darken = true;
      } else if (k == "--eval")
        a.eval = true;
      else if (k == "--stats-csv")
        a.stats_csv = value();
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

// lmsckf_synth_stats: per light level of a generated sequence (mav0/exposure.csv),
// the exposure, gain, sub-frames, mean grey and noise sigma of cam0 - the
// numbers a light sweep is read against (docs/synth.md).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "common/image_noise.h"

namespace {

struct Level {
  int frames = 0;
  double exposure_ms = 0, gain = 0, subframes = 0, mean_grey = 0, sigma = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help") {
    std::fprintf(stderr,
                 "usage: lmsckf_synth_stats DIR   (DIR/mav0/exposure.csv and cam0 images of lmsckf_synth)\n"
                 "  prints, per illumination level (plateaus; ramp frames are skipped), the mean exposure, gain,\n"
                 "  sub-frames, mean grey and noise sigma (Immerkaer, grey levels) of cam0\n");
    return 2;
  }
  const std::string mav0 = std::string(argv[1]) + "/mav0";
  std::ifstream f(mav0 + "/exposure.csv");
  if (!f) {
    std::fprintf(stderr, "lmsckf_synth_stats: error: %s/exposure.csv: cannot open\n", mav0.c_str());
    return 1;
  }
  std::string line;
  std::getline(f, line);
  std::map<double, Level> levels;
  double prev_light = -1.0;
  while (std::getline(f, line)) {
    long long t = 0;
    double exposure = 0, gain = 0, light = 0;
    int sub = 0;
    if (std::sscanf(line.c_str(), "%lld,%lf,%lf,%lf,%d", &t, &exposure, &gain, &light, &sub) != 5) {
      std::fprintf(stderr, "lmsckf_synth_stats: error: %s/exposure.csv: bad row '%s'\n", mav0.c_str(), line.c_str());
      return 1;
    }
    const bool plateau = std::abs(light - prev_light) < 1e-6;
    prev_light = light;
    if (!plateau) continue;  // ramps and the first frame of each level
    const std::string png = mav0 + "/cam0/data/" + std::to_string(t) + ".png";
    const cv::Mat img = cv::imread(png, cv::IMREAD_GRAYSCALE);
    if (img.empty()) {
      std::fprintf(stderr, "lmsckf_synth_stats: error: %s: cannot read\n", png.c_str());
      return 1;
    }
    Level& l = levels[std::round(light * 1e4) / 1e4];
    ++l.frames;
    l.exposure_ms += exposure, l.gain += gain, l.subframes += sub;
    l.mean_grey += cv::mean(img)[0];
    l.sigma += lmsckf::noiseSigmaGrey(img);
  }
  std::printf("light   frames  exposure_ms  gain   subframes  mean_grey  noise_sigma\n");
  for (auto it = levels.rbegin(); it != levels.rend(); ++it) {
    const Level& l = it->second;
    const double n = l.frames;
    std::printf("%6.4f  %6d  %11.2f  %5.2f  %9.2f  %9.1f  %11.2f\n", it->first, l.frames, l.exposure_ms / n, l.gain / n,
                l.subframes / n, l.mean_grey / n, l.sigma / n);
  }
  return 0;
}

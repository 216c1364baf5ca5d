#include "synth/sensor_model.h"

#include <algorithm>
#include <cmath>

#include "synth/random.h"

namespace lmsckf::synth {

cv::Mat applySensor(const cv::Mat& signal_dn, const SensorConfig& cfg, uint64_t seed) {
  cv::Mat out(signal_dn.rows, signal_dn.cols, CV_8UC1);
  PixelNoise noise(seed);
  const double e_per_dn = cfg.full_well_e / 255.0;
  const double dn_per_e = cfg.gain / e_per_dn;
  for (int v = 0; v < signal_dn.rows; ++v) {
    const float* in = signal_dn.ptr<float>(v);
    uint8_t* o = out.ptr<uint8_t>(v);
    for (int u = 0; u < signal_dn.cols; ++u) {
      double e = std::max(0.0, static_cast<double>(in[u])) * e_per_dn;
      if (cfg.noise) e += std::sqrt(e) * noise.gauss() + cfg.read_noise_e * noise.gauss();
      const double dn = e * dn_per_e + cfg.black_level_dn;
      o[u] = static_cast<uint8_t>(std::clamp(std::lround(dn), 0L, 255L));
    }
  }
  return out;
}

FixedPattern FixedPattern::build(const SensorConfig& cfg, int width, int height, uint64_t seed) {
  FixedPattern p;
  p.prnu_gain = cv::Mat(height, width, CV_32F, cv::Scalar(1.0));
  p.dsnu_e = cv::Mat(height, width, CV_32F, cv::Scalar(0.0));
  if (!cfg.noise) return p;
  // Box-Muller (exact tails): a few hot or weak pixels belong to a real pattern.
  Xoshiro256 eng(seed);
  Gaussian<Xoshiro256> gauss(eng);
  std::vector<double> column(static_cast<size_t>(width));
  for (double& c : column) c = cfg.column_fpn_e * gauss();
  for (int v = 0; v < height; ++v) {
    float* g = p.prnu_gain.ptr<float>(v);
    float* d = p.dsnu_e.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      g[u] = static_cast<float>(std::max(0.0, 1.0 + cfg.prnu * gauss()));
      d[u] = static_cast<float>(cfg.dsnu_e * gauss() + column[static_cast<size_t>(u)]);
    }
  }
  return p;
}

namespace {

// Photon (and dark-current) shot noise: Poisson by inversion where the
// Gaussian approximation is poor (few electrons), Gaussian above.
double shotNoise(double mu_e, PixelNoise& noise) {
  constexpr double kPoissonBelow = 20.0;
  if (mu_e >= kPoissonBelow) return mu_e + std::sqrt(mu_e) * noise.gauss();
  const double u = noise.uniform();
  double p = std::exp(-mu_e), cdf = p;
  int k = 0;
  while (u > cdf && k < 200) {
    ++k;
    p *= mu_e / k;
    cdf += p;
  }
  return k;
}

}  // namespace

cv::Mat applySensorEmva(const cv::Mat& signal_dn, const SensorConfig& cfg, const FixedPattern& pattern,
                        const FrameExposure& x, uint64_t seed) {
  cv::Mat out(signal_dn.rows, signal_dn.cols, CV_8UC1);
  PixelNoise noise(seed);
  // Constants in locals: the 8-bit stores may alias anything, so the compiler
  // would otherwise reload them from cfg for every pixel.
  const bool noisy = cfg.noise;
  const double e_per_dn = cfg.full_well_e / 255.0;
  const double full_well = cfg.full_well_e;
  const double K = cfg.systemGain(x.gain);
  const double black = cfg.black_level_dn;
  const double dark_e = cfg.dark_current_eps * x.exposure_ms * 1e-3;
  // Read noise is amplified by the gain, ADC noise is not: one Gaussian in DN.
  const double sigma_dark_dn = std::hypot(K * cfg.read_noise_e, cfg.adc_noise_dn);
  std::vector<double> row_e(static_cast<size_t>(signal_dn.rows), 0.0);
  if (noisy)
    for (double& r : row_e) r = cfg.row_noise_e * noise.gauss();
  for (int v = 0; v < signal_dn.rows; ++v) {
    const float* in = signal_dn.ptr<float>(v);
    const float* prnu = pattern.prnu_gain.ptr<float>(v);
    const float* dsnu = pattern.dsnu_e.ptr<float>(v);
    uint8_t* o = out.ptr<uint8_t>(v);
    const double offset_dn = K * row_e[static_cast<size_t>(v)] + black;
    for (int u = 0; u < signal_dn.cols; ++u) {
      const double mu = std::max(0.0, static_cast<double>(in[u])) * e_per_dn * prnu[u] + dark_e;
      double e = noisy ? shotNoise(mu, noise) : mu;
      e = std::min(e + dsnu[u], full_well);  // the pixel saturates at its full well
      double dn = K * e + offset_dn;
      if (noisy) dn += sigma_dark_dn * noise.gauss();
      o[u] = static_cast<uint8_t>(std::clamp(dn, 0.0, 255.0) + 0.5);  // round half up, clip to 8 bit
    }
  }
  return out;
}

double emvaMeanGrey(const SensorConfig& cfg, double signal_nominal_dn, const FrameExposure& x) {
  const double e = signal_nominal_dn * (x.exposure_ms / cfg.exposure_ms) * (cfg.full_well_e / 255.0) +
                   cfg.dark_current_eps * x.exposure_ms * 1e-3;
  return std::min(255.0, cfg.systemGain(x.gain) * std::min(e, cfg.full_well_e) + cfg.black_level_dn);
}

}  // namespace lmsckf::synth

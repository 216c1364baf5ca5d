#include "synth/auto_exposure.h"

#include <algorithm>
#include <cmath>

namespace lmsckf::synth {

FrameExposure splitExposure(const AutoExposureConfig& ae, double max_exposure_ms, double product_ms) {
  FrameExposure x;
  for (double g : ae.gain_steps) {
    x.gain = g;
    if (product_ms / g <= max_exposure_ms * (1.0 + 1e-9)) break;
  }
  x.exposure_ms = std::clamp(product_ms / x.gain, ae.min_exposure_ms, max_exposure_ms);
  return x;
}

std::vector<FrameExposure> runAutoExposure(const AutoExposureConfig& ae, double nominal_exposure_ms,
                                           double max_exposure_ms, double black_dn, double frame_dt_s, size_t n,
                                           const MeanGreyFn& mean_grey) {
  std::vector<FrameExposure> out;
  if (n == 0) return out;
  const double p_lo = ae.min_exposure_ms * ae.gain_steps.front();
  const double p_hi = max_exposure_ms * ae.gain_steps.back();
  auto product = [](const FrameExposure& x) { return x.exposure_ms * x.gain; };
  // Exposure-gain product that frame k's metering asks for (no lag): the signal
  // above black is proportional to the product.
  auto wanted = [&](size_t k, const FrameExposure& x) {
    const double above = std::max(mean_grey(k, x) - black_dn, 0.25);
    return std::clamp(product(x) * (ae.target_mean_dn - black_dn) / above, p_lo, p_hi);
  };
  // Frame 0: converged on its own light (a few fixed-point steps, saturation included).
  double p = std::clamp(nominal_exposure_ms * ae.gain_steps.front(), p_lo, p_hi);
  for (int it = 0; it < 6; ++it) p = wanted(0, splitExposure(ae, max_exposure_ms, p));
  std::vector<double> products(n);
  products[0] = p;
  out.push_back(splitExposure(ae, max_exposure_ms, p));
  const double alpha = ae.tau_s > 0.0 ? 1.0 - std::exp(-frame_dt_s / ae.tau_s) : 1.0;
  const size_t d = static_cast<size_t>(std::max(ae.delay_frames, 1));
  for (size_t k = 1; k < n; ++k) {
    // The newest frame whose mean the controller has seen (before the first
    // delay elapses it still sees frame 0).
    const size_t j = k >= d ? k - d : 0;
    const double target = wanted(j, out[j]);
    // First-order lag in log space: equal steps for equal light ratios.
    p = std::exp(std::log(products[k - 1]) + alpha * (std::log(target) - std::log(products[k - 1])));
    products[k] = std::clamp(p, p_lo, p_hi);
    out.push_back(splitExposure(ae, max_exposure_ms, products[k]));
  }
  return out;
}

}  // namespace lmsckf::synth

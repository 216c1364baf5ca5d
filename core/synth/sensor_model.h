#pragma once
// Camera sensor models: signal (mean DN at unit analog gain, exposure included)
// to an 8-bit image.
//
// `legacy` (default; the generator's original model, kept bit-identical):
//   electrons = signal * e_per_dn; photon shot noise (Gaussian, sigma =
//   sqrt(e)); read noise; gain; black level; rounding to 8 bit with clipping.
//
// `emva1288`: the linear camera model of EMVA 1288 (release 4.0, section 2),
// per pixel: photo-electrons mu_e = signal * e_per_dn * (1 + PRNU_i) plus dark
// current mu_d = I_dark * t_exp; their shot noise (Poisson below 20 e-,
// Gaussian above); DSNU_i (fixed offset, per pixel and column); saturation at
// the full well; a per-row offset per frame (row noise); read noise; analog
// gain g with system gain K = g * 255 / full_well [DN/e-]; ADC noise (after the
// gain); black level; rounding to 8 bit with clipping. The dark noise in DN,
// sigma_y.dark^2 = K^2 (sigma_read^2 + sigma_row^2) + sigma_adc^2 + 1/12,
// grows with the gain as in a real camera.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "synth/auto_exposure.h"

namespace lmsckf::synth {

/// Sensor constants of both cameras (YAML map `sensor`; the file comment gives the models).
struct SensorConfig {
  std::string model = "legacy";   ///< legacy | emva1288
  double target_mean_dn = 110.0;  ///< mean grey of a normally lit frame at nominal exposure (sets the radiance scale)
  double full_well_e = 6000.0;    ///< electrons at DN 255 at unit gain (saturation capacity)
  double read_noise_e = 5.0;      ///< electrons RMS (temporal dark noise before the gain)
  double gain = 1.0;              ///< analog gain (emva1288: the fixed gain when auto-exposure is off)
  double black_level_dn = 1.0;    ///< offset added before rounding, DN
  double exposure_ms = 5.0;       ///< nominal exposure in normal light
  double max_exposure_ms = 20.0;  ///< longest exposure (auto-exposure in the dark)
  double vignetting_power = 2.0;  ///< natural vignetting cos^k of the ray angle
  bool noise = true;              ///< false: the noise-free mean (no temporal noise, no fixed pattern)
  // emva1288 only:
  double dark_current_eps = 0.0;  ///< mean dark current [e-/s] (adds signal and its shot noise)
  double dsnu_e = 0.0;            ///< dark signal non-uniformity, per pixel [e- RMS], fixed per camera and seed
  double column_fpn_e = 0.0;      ///< per-column offset [e- RMS], fixed per camera and seed (part of DSNU)
  double prnu = 0.0;              ///< photo-response non-uniformity, relative RMS (0.01 = 1 %), fixed
  double row_noise_e = 0.0;       ///< per-row offset [e- RMS], new every frame
  double adc_noise_dn = 0.0;      ///< noise after the gain [DN RMS]
  AutoExposureConfig ae;          ///< auto-exposure (emva1288; legacy has its own with `blur`)

  bool isEmva() const { return model == "emva1288"; }
  /// System gain K [DN per e-] at analog gain g.
  double systemGain(double g) const { return g * 255.0 / full_well_e; }
};

/// Legacy model: signal (mean DN at unit gain, CV_32F) to an 8-bit image with
/// the sensor's noise; deterministic for a given `seed`.
cv::Mat applySensor(const cv::Mat& signal_dn, const SensorConfig& cfg, uint64_t seed);

/// Fixed-pattern noise of one camera (EMVA 1288 spatial non-uniformities):
/// fixed for a camera and sequence seed, the same in every frame.
struct FixedPattern {
  cv::Mat prnu_gain;  ///< CV_32F, 1 + PRNU_i
  cv::Mat dsnu_e;     ///< CV_32F, DSNU_i + column offset [e-]
  /// Zero pattern (gain 1, offset 0) when the config has no non-uniformity or no noise.
  static FixedPattern build(const SensorConfig& cfg, int width, int height, uint64_t seed);
};

/// EMVA 1288 model: signal (mean DN at unit gain for this exposure, CV_32F) to
/// an 8-bit image at exposure/gain `x`; temporal noise deterministic per `seed`.
cv::Mat applySensorEmva(const cv::Mat& signal_dn, const SensorConfig& cfg, const FixedPattern& pattern,
                        const FrameExposure& x, uint64_t seed);

/// Mean grey [DN] of a frame whose mean signal (DN at unit gain, nominal
/// exposure) is `signal_nominal_dn`, at exposure/gain x (no noise, clipped at 255).
double emvaMeanGrey(const SensorConfig& cfg, double signal_nominal_dn, const FrameExposure& x);

}  // namespace lmsckf::synth

#pragma once
// Auto-exposure: a controller that drives the mean grey of the frames to a
// target, with a frame delay and a first-order lag, lengthening the exposure
// up to a cap before it raises the analog gain in discrete steps (as camera
// AEC/AGC units do: exposure first, because gain amplifies the read noise).
#include <cstddef>
#include <functional>
#include <vector>

namespace lmsckf::synth {

/// The controller's parameters (YAML sensor.ae; the emva1288 sensor model only).
struct AutoExposureConfig {
  bool enabled = true;            ///< false: every frame at the sensor's nominal exposure and gain
  double target_mean_dn = 110.0;  ///< mean grey the controller aims at
  double tau_s = 0.15;            ///< first-order lag (time constant) of the exposure-gain product; 0 = none
  int delay_frames = 1;           ///< a frame's mean acts on the exposure of the frame this many frames later
  std::vector<double> gain_steps = {1.0, 2.0, 3.0, 4.0};  ///< analog gains available, ascending
  double min_exposure_ms = 0.1;                           ///< shortest exposure, ms
};

/// Exposure and analog gain of one frame.
struct FrameExposure {
  double exposure_ms = 5.0;  ///< ms
  double gain = 1.0;         ///< analog gain (one of gain_steps under auto-exposure)
};

/// Mean grey [DN] that frame k would have with exposure/gain x (the metering).
using MeanGreyFn = std::function<double(size_t k, const FrameExposure& x)>;

/// Runs the controller over frames 0..n-1 at `frame_dt_s`. Frame 0 starts
/// converged (its own metering, no lag). `black_dn` is the sensor's black level
/// (the controller scales the signal above it). Deterministic, sequential. Returns n exposures; the product
/// stays within [min_exposure_ms x lowest gain, max_exposure_ms x highest gain]. gain_steps must not be empty.
std::vector<FrameExposure> runAutoExposure(const AutoExposureConfig& ae, double nominal_exposure_ms,
                                           double max_exposure_ms, double black_dn, double frame_dt_s, size_t n,
                                           const MeanGreyFn& mean_grey);

/// The exposure/gain split of an exposure-gain product [ms]: the lowest gain
/// step whose exposure fits under the cap (longest exposure at the top gain).
FrameExposure splitExposure(const AutoExposureConfig& ae, double max_exposure_ms, double product_ms);

}  // namespace lmsckf::synth

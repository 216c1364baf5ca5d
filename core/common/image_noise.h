#pragma once
// Sensor noise level of a mono8 image, shared by the enhancer and the tracker
// (noise-aware enhancement, ZNCC thresholds):
// a dark frame (or its enhanced version, whose gain amplifies the noise) lowers
// the correlation of even a perfect match, so a fixed threshold that rejects
// look-alikes on bright frames starves the dark ones.
#include <opencv2/core.hpp>

namespace lmsckf {

/// Standard deviation (grey levels) of the additive noise of `img` (mono8).
/// Immerkaer's (1996) mask N = [1 -2 1; -2 4 -2; 1 -2 1] cancels any locally
/// planar intensity and passes white noise with gain 6 (sum of N^2 = 36); the
/// median of |N * I| (not the mean: texture and edges respond too, but
/// rarely cover half the image) / 0.6745 / 6 is the noise sigma of a
/// Gaussian. Sampled every `step` pixels in both directions (the level, not
/// the exact value, is wanted). 0 for images smaller than 3x3.
double noiseSigmaGrey(const cv::Mat& img, int step = 8);

}  // namespace lmsckf

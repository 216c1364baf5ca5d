#pragma once
// A simulated dark exposure of a real frame (the TUNING family's darkened
// EuRoC frames and `lmsckf_enhance --darken`): a sensor at `gain` x the light
// of the original, with photon shot noise and read noise, rounded to 8 bits:
//   out = clamp(round(gain I + n), 0, 255),  n ~ N(0, read_sigma^2 + shot_dn gain I)
// `shot_dn` is the conversion gain in grey levels per electron (the variance of
// the shot noise in grey levels^2 per grey level of signal); 0 = read noise only
// (the model of docs/enhance.md's earlier tables, bit-identical to it).
#include <opencv2/core.hpp>
#include <string>

namespace lmsckf::enhance {

/// Parameters of the simulated dark exposure (the file comment gives the model).
struct DarkeningModel {
  double gain = 1.0;        ///< light multiplier (0, 1]
  double read_sigma = 0.0;  ///< grey levels RMS
  double shot_dn = 0.0;     ///< grey levels per electron
  unsigned seed = 1;        ///< base seed of a run (darkeningSeed)
};

/// Parses "GAIN,READ_SIGMA[,SEED[,SHOT_DN]]"; throws InputError(source, ...) on anything else, a GAIN outside
/// (0, 1] or a negative READ_SIGMA or SHOT_DN.
DarkeningModel parseDarkening(const std::string& text, const std::string& source = "--darken");

/// Darkens a CV_8UC1 image; the noise comes from std::mt19937(rng_seed) with
/// std::normal_distribution, pixel by pixel in row-major order (deterministic). Returns a new image (the input
/// is not modified); throws InputError for an empty or non-CV_8UC1 input.
cv::Mat darkenImage(const cv::Mat& mono8, const DarkeningModel& m, unsigned rng_seed);

/// The seed lmsckf_enhance uses for image number `salt` of a run (seed * 7919 + salt).
inline unsigned darkeningSeed(const DarkeningModel& m, unsigned salt) {
  return m.seed * 7919u + salt;
}

}  // namespace lmsckf::enhance

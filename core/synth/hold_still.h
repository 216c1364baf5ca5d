#pragma once
// "The same clip with the platform held still first" (issue 16's reference for a start in motion): the body
// rests at the trajectory's pose of the window start for a while, then speeds up smoothly into the trajectory
// and follows it at its own pace. A clip rendered with it and a clip of the same motion that starts in flight
// see the same motion (and, with a light preset, the same light) after the hold, so their errors over that
// motion compare a static start with a dynamic one.
#include <string>
#include <vector>

#include "dataset/ground_truth.h"

namespace lmsckf::synth {

/// The hold and the speed-up into the trajectory, s.
struct HoldStill {
  double hold_s = 0.0;  ///< at rest at the pose of the window start; 0 = no hold
  double ramp_s = 1.0;  ///< then speeding up: the time rate of the path rises as (1 - cos) from 0 to 1
  /// Seconds after the window start at which the held body is on the trajectory at full pace: hold + ramp.
  double joinTime() const { return hold_s + ramp_s; }
  /// The trajectory time (s after the window start) the held body is at when it joins: ramp / 2, as the
  /// ramp's mean pace is one half.
  double joinPathTime() const { return 0.5 * ramp_s; }
  /// Path time (s after the window start) at time u (s after the window start) of the held clip: 0 while
  /// held, the integral of the (1 - cos) pace during the ramp, then u - hold - ramp/2.
  double pathTime(double u_s) const;
};

/// 200 Hz pose samples of the held motion, from `pre_s` before the window start (at rest) to `length_s`
/// after it. Stamps: the window start's stamp (`start_s` after the first sample of `samples`, on the 200 Hz
/// grid) + u. The poses are the spline fitted to `samples` (knot spacing `knot_dt_s`) at pathTime(u), so the
/// motion after the join equals that spline's. Throws InputError(source) when the trajectory ends before
/// the held motion does.
std::vector<GroundTruthSample> holdStillSamples(const std::vector<GroundTruthSample>& samples, double start_s,
                                                double length_s, double pre_s, const HoldStill& hold, double knot_dt_s,
                                                const std::string& source);

}  // namespace lmsckf::synth

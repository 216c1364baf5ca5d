#pragma once
// Pairs each estimated pose with a ground-truth pose at (nearly) the same
// time.
//
// Acceptance follows evo's `associate_trajectories`: an estimate is kept when
// the nearest ground-truth stamp is within `max_dt_ns` (default 20 ms). The
// ground-truth pose used is then either
//   kNearest      that nearest sample (exactly evo's behaviour), or
//   kInterpolate  (default) the ground truth interpolated at the estimate's
//                 stamp: linear in position, slerp in orientation, between
//                 the two samples bracketing it, provided they are at most
//                 `max_interpolation_gap_ns` apart (no dropout in between);
//                 otherwise the nearest sample.
// Interpolation removes the up-to-half-a-GT-period time offset nearest
// association leaves (2.5 ms at EuRoC's 200 Hz: ~5 mm at 2 m/s).
#include <cstdint>
#include <string>
#include <vector>

#include "eval/trajectory.h"

namespace lmsckf::eval {

/// Which ground-truth pose an accepted estimate is paired with (file comment).
enum class AssociationMode { kInterpolate, kNearest };

/// "interpolate" | "nearest"; throws InputError otherwise.
AssociationMode parseAssociationMode(const std::string& name);
/// The name parseAssociationMode accepts.
std::string toString(AssociationMode mode);

/// Acceptance and interpolation limits (file comment).
struct AssociationOptions {
  int64_t max_dt_ns = 20'000'000;  ///< an estimate farther than this from every GT stamp is dropped, ns
  AssociationMode mode = AssociationMode::kInterpolate;
  int64_t max_interpolation_gap_ns = 100'000'000;  ///< wider GT gaps fall back to the nearest sample, ns
};

/// An estimate and the ground truth at its time.
struct PosePair {
  int64_t t_ns = 0;  ///< the estimate's stamp
  StampedPose est;
  StampedPose gt;  ///< at t_ns (interpolated) or at the nearest GT stamp
};

/// The result of associate().
struct Association {
  std::vector<PosePair> pairs;  ///< in estimate order
  size_t est_total = 0;         ///< estimates given
  size_t est_unmatched = 0;     ///< estimates with no GT within max_dt_ns
};

/// Pairs every estimate of `est` with `gt` (both time-ordered); an empty gt leaves every estimate unmatched.
Association associate(const Trajectory& est, const Trajectory& gt, const AssociationOptions& options = {});

/// Ground truth at time t (linear / slerp between neighbours); requires
/// gt.front().t_ns <= t_ns <= gt.back().t_ns (InputError("ground truth") otherwise).
StampedPose interpolate(const Trajectory& gt, int64_t t_ns);

}  // namespace lmsckf::eval

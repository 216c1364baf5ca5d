#pragma once
// Relative pose error over fixed travelled distances, as
// rpg_trajectory_evaluation's sub-trajectory errors (Zhang & Scaramuzza,
// IROS 2018), with fixed lengths (e.g. 1, 2, 5 m) instead of percentages of
// the path:
//   for every start pair i, the end pair j is the one whose ground-truth path
//   length since i is closest to d, accepted when within tolerance * d;
//   E = (T_gt,i^-1 T_gt,j)^-1 (T_est,i^-1 T_est,j)
//   translation error |t(E)| [m] (also as % of d), rotation error angle(R(E)) [rad].
// This is also evo's RPE (`-d <d> -u m --all_pairs`, pose relation "full").
// The estimate should already be aligned (only scale matters for se3-invariant
// relative errors; use applyAlignment for sim3).
#include <vector>

#include "eval/association.h"
#include "eval/statistics.h"

namespace lmsckf::eval {

/// RPE at one travelled distance.
struct RpeResult {
  double distance_m = 0.0;  ///< d
  ErrorStats translation_m;
  ErrorStats translation_percent;  ///< 100 * |t(E)| / d
  ErrorStats rotation_rad;
};

/// The distances to score and how far a sub-trajectory may miss them.
struct RpeOptions {
  std::vector<double> distances_m{1.0, 2.0, 5.0};
  double tolerance_fraction = 0.1;  ///< accepted |path(j) - path(i) - d| <= tolerance_fraction * d
};

/// One result per distance (count 0 when the path is shorter than d).
std::vector<RpeResult> computeRpe(const std::vector<PosePair>& pairs, const RpeOptions& options = {});

/// Cumulative ground-truth path length at each pair [m].
std::vector<double> pathLengths(const std::vector<PosePair>& pairs);

}  // namespace lmsckf::eval

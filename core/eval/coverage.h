#pragma once
// How much of the ground-truth time span the estimate covers.
//
// An interval between two consecutive estimates counts as covered when they
// are at most `max_gap_ns` apart (default 0.25 s, i.e. 5 missed camera frames
// at 20 Hz); each estimate also covers up to half the typical (median)
// estimate period on either side, so a complete camera-rate trajectory over
// the ground truth's span gives 100 %. Everything is clipped to the
// ground-truth span [gt.front, gt.back].
#include <cstdint>

#include "eval/trajectory.h"

namespace lmsckf::eval {

/// Coverage of one estimate; all zeros when gt has fewer than 2 poses (and all but gt_span_s without estimates).
struct Coverage {
  double gt_span_s = 0.0;  ///< GT end - GT start
  double covered_s = 0.0;  ///< covered time inside the GT span
  double fraction = 0.0;   ///< covered / GT span
  /// covered / (GT end - max(GT start, first estimate)): "after initialization".
  double fraction_after_first = 0.0;
  double first_estimate_delay_s = 0.0;  ///< first estimate - GT start (>= 0)
  double max_gap_s = 0.0;               ///< largest gap between consecutive estimates inside the GT span
};

/// Coverage of `est` over `gt` (both time-ordered); `max_gap_ns`: the longest interval still counted as covered.
Coverage computeCoverage(const Trajectory& est, const Trajectory& gt, int64_t max_gap_ns = 250'000'000);

}  // namespace lmsckf::eval

#pragma once
// Absolute trajectory error after alignment (evo APE, rpg "abs_e"):
//   translation  e_k = | p_gt,k - (s R p_est,k + t) |                [m]
//   rotation     a_k = angle( R_gt,k^T (R R_est,k) )                 [rad]
// (the angle of the rotation part of E_k = T_gt,k^-1 T_aligned,k, evo's
// `rotation_angle_rad` pose relation).
#include <vector>

#include "eval/alignment.h"
#include "eval/association.h"
#include "eval/statistics.h"

namespace lmsckf::eval {

/// ATE of one sequence.
struct AteResult {
  Alignment alignment;  ///< the fitted alignment (estimate -> ground truth)
  ErrorStats translation_m;
  ErrorStats rotation_rad;
  std::vector<double> translation_errors_m;  ///< per pair, in pair order
  std::vector<double> rotation_errors_rad;   ///< per pair, in pair order
};

/// Aligns (mode) and scores. Throws InputError("alignment", ...) when there
/// are too few pairs for the mode.
AteResult computeAte(const std::vector<PosePair>& pairs, AlignmentMode mode);

/// Applies an alignment to the estimate (position and orientation) of every pair (for RPE and plots); returns
/// a copy.
std::vector<PosePair> applyAlignment(const std::vector<PosePair>& pairs, const Alignment& alignment);

}  // namespace lmsckf::eval

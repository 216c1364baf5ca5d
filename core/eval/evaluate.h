#pragma once
// One sequence, every metric: associate -> align -> ATE, RPE, coverage.
#include <string>
#include <vector>

#include "eval/association.h"
#include "eval/ate.h"
#include "eval/coverage.h"
#include "eval/rpe.h"

namespace lmsckf::eval {

/// Options of every step of evaluateSequence.
struct EvaluationOptions {
  AssociationOptions association;
  AlignmentMode alignment = AlignmentMode::kPosYaw;
  RpeOptions rpe;
  int64_t coverage_max_gap_ns = 250'000'000;  ///< computeCoverage's max_gap_ns
  size_t min_pairs = 10;                      ///< fewer associated poses is an error (scores would mean nothing)
};

/// Every metric of one sequence.
struct SequenceEvaluation {
  std::string name;
  size_t est_poses = 0;
  size_t gt_poses = 0;
  size_t pairs = 0;  ///< associated poses
  AteResult ate;
  std::vector<RpeResult> rpe;  ///< one per options.rpe.distances_m, on the aligned pairs
  Coverage coverage;
  double gt_path_length_m = 0.0;  ///< over the associated span
  /// max |p_est,k - p_est,0| over the whole estimate, no alignment: for static
  /// sequences, where alignment is undefined and drift is the metric.
  double est_max_displacement_m = 0.0;
  /// RMS distance of the associated GT positions from their centroid [m].
  /// Below ~0.2 m the alignment (a yaw, a rotation) is barely determined by
  /// positions and the rotation error reflects the alignment, not the estimate.
  double gt_position_spread_m = 0.0;
  std::vector<PosePair> aligned_pairs;  ///< estimate aligned to GT (for plots)
};

/// Throws InputError naming `name` when there are fewer than
/// options.min_pairs associated poses.
SequenceEvaluation evaluateSequence(const std::string& name, const Trajectory& est, const Trajectory& gt,
                                    const EvaluationOptions& options = {});

/// Max |p_k - p_0| of a trajectory (0 when empty).
double maxDisplacementFromStart(const Trajectory& trajectory);

}  // namespace lmsckf::eval

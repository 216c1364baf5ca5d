#include "eval/evaluate.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace lmsckf::eval {

double maxDisplacementFromStart(const Trajectory& trajectory) {
  double m = 0.0;
  for (const StampedPose& p : trajectory) m = std::max(m, (p.p_W_B - trajectory.front().p_W_B).norm());
  return m;
}

SequenceEvaluation evaluateSequence(const std::string& name, const Trajectory& est, const Trajectory& gt,
                                    const EvaluationOptions& options) {
  SequenceEvaluation r;
  r.name = name;
  r.est_poses = est.size();
  r.gt_poses = gt.size();
  const Association assoc = associate(est, gt, options.association);
  r.pairs = assoc.pairs.size();
  if (assoc.pairs.size() < std::max<size_t>(options.min_pairs, 1)) {
    throw InputError(name, "only " + std::to_string(assoc.pairs.size()) + " of " + std::to_string(est.size()) +
                               " estimated poses have ground truth within " +
                               std::to_string(options.association.max_dt_ns / 1'000'000) + " ms (need " +
                               std::to_string(options.min_pairs) + "); wrong files or clock offset?");
  }
  try {
    r.ate = computeAte(assoc.pairs, options.alignment);
  } catch (const InputError& e) {
    throw InputError(name, e.what());
  }
  r.aligned_pairs = applyAlignment(assoc.pairs, r.ate.alignment);
  r.rpe = computeRpe(r.aligned_pairs, options.rpe);
  r.coverage = computeCoverage(est, gt, options.coverage_max_gap_ns);
  const std::vector<double> s = pathLengths(assoc.pairs);
  r.gt_path_length_m = s.empty() ? 0.0 : s.back();
  r.est_max_displacement_m = maxDisplacementFromStart(est);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const PosePair& p : assoc.pairs) centroid += p.gt.p_W_B;
  centroid /= static_cast<double>(assoc.pairs.size());
  double sq = 0.0;
  for (const PosePair& p : assoc.pairs) sq += (p.gt.p_W_B - centroid).squaredNorm();
  r.gt_position_spread_m = std::sqrt(sq / static_cast<double>(assoc.pairs.size()));
  return r;
}

}  // namespace lmsckf::eval

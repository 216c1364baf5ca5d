#include "eval/ate.h"

#include <Eigen/Geometry>

namespace lmsckf::eval {

std::vector<PosePair> applyAlignment(const std::vector<PosePair>& pairs, const Alignment& alignment) {
  std::vector<PosePair> out = pairs;
  for (PosePair& p : out) {
    p.est.p_W_B = alignment.applyToPoint(p.est.p_W_B);
    p.est.q_W_B_hamilton =
        Eigen::Quaterniond(alignment.applyToRotation(p.est.q_W_B_hamilton.toRotationMatrix())).normalized();
  }
  return out;
}

AteResult computeAte(const std::vector<PosePair>& pairs, AlignmentMode mode) {
  std::vector<Eigen::Vector3d> p_est, p_gt;
  p_est.reserve(pairs.size());
  p_gt.reserve(pairs.size());
  for (const PosePair& p : pairs) {
    p_est.push_back(p.est.p_W_B);
    p_gt.push_back(p.gt.p_W_B);
  }
  AteResult r;
  r.alignment = align(p_est, p_gt, mode);
  r.translation_errors_m.reserve(pairs.size());
  r.rotation_errors_rad.reserve(pairs.size());
  for (const PosePair& p : pairs) {
    r.translation_errors_m.push_back((p.gt.p_W_B - r.alignment.applyToPoint(p.est.p_W_B)).norm());
    const Eigen::Matrix3d R_err = p.gt.q_W_B_hamilton.toRotationMatrix().transpose() *
                                  r.alignment.applyToRotation(p.est.q_W_B_hamilton.toRotationMatrix());
    r.rotation_errors_rad.push_back(Eigen::AngleAxisd(R_err).angle());
  }
  r.translation_m = computeStats(r.translation_errors_m);
  r.rotation_rad = computeStats(r.rotation_errors_rad);
  return r;
}

}  // namespace lmsckf::eval

#include "eval/rpe.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lmsckf::eval {

std::vector<double> pathLengths(const std::vector<PosePair>& pairs) {
  std::vector<double> s(pairs.size(), 0.0);
  for (size_t k = 1; k < pairs.size(); ++k) s[k] = s[k - 1] + (pairs[k].gt.p_W_B - pairs[k - 1].gt.p_W_B).norm();
  return s;
}

namespace {

Eigen::Isometry3d toIso(const StampedPose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.q_W_B_hamilton.toRotationMatrix();
  T.translation() = p.p_W_B;
  return T;
}

}  // namespace

std::vector<RpeResult> computeRpe(const std::vector<PosePair>& pairs, const RpeOptions& options) {
  const std::vector<double> s = pathLengths(pairs);
  std::vector<RpeResult> results;
  for (double d : options.distances_m) {
    std::vector<double> trans, pct, rot;
    const double tol = options.tolerance_fraction * d;
    for (size_t i = 0; i < pairs.size(); ++i) {
      const double target = s[i] + d;
      // s is non-decreasing: the closest j is at the first s[j] >= target or just before it.
      const size_t hi =
          static_cast<size_t>(std::lower_bound(s.begin() + static_cast<long>(i), s.end(), target) - s.begin());
      size_t best = pairs.size();
      double best_err = tol;
      for (size_t j : {hi - 1, hi}) {
        if (j <= i || j >= pairs.size()) continue;
        const double err = std::abs(s[j] - target);
        if (err <= best_err) {
          best_err = err;
          best = j;
        }
      }
      if (best == pairs.size()) continue;
      const Eigen::Isometry3d d_gt = toIso(pairs[i].gt).inverse() * toIso(pairs[best].gt);
      const Eigen::Isometry3d d_est = toIso(pairs[i].est).inverse() * toIso(pairs[best].est);
      const Eigen::Isometry3d E = d_gt.inverse() * d_est;
      trans.push_back(E.translation().norm());
      pct.push_back(100.0 * E.translation().norm() / d);
      rot.push_back(Eigen::AngleAxisd(E.linear()).angle());
    }
    RpeResult r;
    r.distance_m = d;
    r.translation_m = computeStats(trans);
    r.translation_percent = computeStats(pct);
    r.rotation_rad = computeStats(rot);
    results.push_back(r);
  }
  return results;
}

}  // namespace lmsckf::eval

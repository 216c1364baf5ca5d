#include "eval/association.h"

#include <algorithm>

#include "common/error.h"

namespace lmsckf::eval {

AssociationMode parseAssociationMode(const std::string& name) {
  if (name == "interpolate") return AssociationMode::kInterpolate;
  if (name == "nearest") return AssociationMode::kNearest;
  throw InputError("--assoc", "unknown association mode '" + name + "' (interpolate | nearest)");
}

std::string toString(AssociationMode mode) {
  return mode == AssociationMode::kNearest ? "nearest" : "interpolate";
}

namespace {

StampedPose lerpPose(const StampedPose& a, const StampedPose& b, int64_t t_ns) {
  const double span = static_cast<double>(b.t_ns - a.t_ns);
  const double u = span > 0.0 ? static_cast<double>(t_ns - a.t_ns) / span : 0.0;
  StampedPose out;
  out.t_ns = t_ns;
  out.p_W_B = (1.0 - u) * a.p_W_B + u * b.p_W_B;
  out.q_W_B_hamilton = a.q_W_B_hamilton.slerp(u, b.q_W_B_hamilton).normalized();
  return out;
}

// Index of the first GT sample with stamp >= t (gt.size() if none).
size_t lowerIndex(const Trajectory& gt, int64_t t_ns) {
  const auto it =
      std::lower_bound(gt.begin(), gt.end(), t_ns, [](const StampedPose& p, int64_t t) { return p.t_ns < t; });
  return static_cast<size_t>(it - gt.begin());
}

}  // namespace

StampedPose interpolate(const Trajectory& gt, int64_t t_ns) {
  if (gt.empty() || t_ns < gt.front().t_ns || t_ns > gt.back().t_ns) {
    throw InputError("ground truth", "interpolation time outside its span");
  }
  const size_t hi = lowerIndex(gt, t_ns);
  if (gt[hi].t_ns == t_ns || hi == 0) return gt[hi];
  return lerpPose(gt[hi - 1], gt[hi], t_ns);
}

Association associate(const Trajectory& est, const Trajectory& gt, const AssociationOptions& options) {
  Association out;
  out.est_total = est.size();
  if (gt.empty()) {
    out.est_unmatched = est.size();
    return out;
  }
  for (const StampedPose& e : est) {
    const size_t hi = lowerIndex(gt, e.t_ns);
    // Nearest of gt[hi - 1] and gt[hi].
    size_t nearest = hi;
    if (hi == gt.size() || (hi > 0 && e.t_ns - gt[hi - 1].t_ns <= gt[hi].t_ns - e.t_ns)) nearest = hi - 1;
    const int64_t dt = std::llabs(gt[nearest].t_ns - e.t_ns);
    if (dt > options.max_dt_ns) {
      ++out.est_unmatched;
      continue;
    }
    PosePair pair;
    pair.t_ns = e.t_ns;
    pair.est = e;
    pair.gt = gt[nearest];
    if (options.mode == AssociationMode::kInterpolate && dt != 0 && hi > 0 && hi < gt.size() &&
        gt[hi].t_ns - gt[hi - 1].t_ns <= options.max_interpolation_gap_ns) {
      pair.gt = lerpPose(gt[hi - 1], gt[hi], e.t_ns);
    }
    out.pairs.push_back(pair);
  }
  return out;
}

}  // namespace lmsckf::eval

#include "msckf/window.h"

#include <algorithm>
#include <cmath>

#include "msckf/augmentation.h"
#include "msckf/update.h"

namespace lmsckf::msckf {

void UpdateStats::add(const UpdateStats& o) {
  candidates += o.candidates;
  used += o.used;
  chi2_rejected += o.chi2_rejected;
  triangulation_failed += o.triangulation_failed;
  rows += o.rows;
  max_nis_per_dof = std::max(max_nis_per_dof, o.max_nis_per_dof);
}

std::vector<int64_t> findRedundantClones(const FilterState& x, double tracking_rate, const MsckfConfig& config) {
  std::vector<int64_t> ids;
  if (x.clones.size() < 5) return ids;
  // Key clone: the 4th newest; candidates: the 3rd and 2nd newest (S-MSCKF).
  auto key = x.clones.end();
  for (int i = 0; i < 4; ++i) --key;
  auto cand = std::next(key);
  auto first = x.clones.begin();
  const Eigen::Matrix3d R_key = key->second.R_C0_G();
  const Eigen::Vector3d p_key = key->second.p_G_C0;
  for (int i = 0; i < 2; ++i) {
    const double angle = Eigen::AngleAxisd(cand->second.R_C0_G() * R_key.transpose()).angle();
    const double dist = (cand->second.p_G_C0 - p_key).norm();
    if (angle < config.prune_rotation_rad && dist < config.prune_translation_m &&
        tracking_rate > config.prune_tracking_rate) {
      ids.push_back(cand->first);
      ++cand;
    } else {
      ids.push_back(first->first);
      ++first;
    }
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

VisualUpdater::VisualUpdater(const MsckfConfig& config, const Eigen::Isometry3d& T_C1_C0, double fu_px)
    : config_(config),
      T_C1_C0_(T_C1_C0),
      chi2_(config.chi2_confidence),
      sigma2_(std::pow(config.pixel_noise_px / fu_px, 2)),
      g_G_(gravityVector(config.gravity_mps2)) {
  triangulation_.max_reproj_norm = config.triangulation.max_reproj_px / fu_px;
  triangulation_.min_parallax = config.triangulation.min_parallax;
  triangulation_.min_depth_m = config.triangulation.min_depth_m;
  triangulation_.max_depth_m = config.triangulation.max_depth_m;
  triangulation_.max_iterations = config.triangulation.max_iterations;
}

FrameTracks VisualUpdater::addObservations(const FeatureFrame& frame) {
  FrameTracks out;
  out.ids.reserve(frame.features.size());
  int tracked = 0;
  for (const FeatureObservation& o : frame.features) {
    if (!o.xy0_norm.allFinite() || (o.has_cam1 && !o.xy1_norm.allFinite())) {
      ++out.dropped;
      continue;
    }
    StereoObservation z;
    z.xy0 = o.xy0_norm;
    z.has_cam1 = o.has_cam1;
    z.xy1 = o.xy1_norm;
    auto it = features_.find(o.id);
    if (it != features_.end()) {
      ++tracked;
    } else {
      it = features_.emplace(o.id, Feature()).first;
      it->second.id = o.id;
    }
    it->second.observations[frame.t_ns] = z;
    out.ids.push_back(o.id);
  }
  std::sort(out.ids.begin(), out.ids.end());
  out.ids.erase(std::unique(out.ids.begin(), out.ids.end()), out.ids.end());
  out.tracking_rate = out.ids.empty() ? 0.0 : static_cast<double>(tracked) / static_cast<double>(out.ids.size());
  return out;
}

// Triangulates (if needed), builds the projected Jacobian on `clone_ids` and
// gates it. Returns true and appends to `out` when the feature passes.
bool VisualUpdater::gateFeature(Feature& f, const FilterState& x, const std::vector<int64_t>& clone_ids,
                                FeatureGate& gate, std::vector<FeatureJacobian>& out, UpdateStats& stats) const {
  if (!f.initialized) {
    const std::vector<View> views = collectViews(f, x.clones, T_C1_C0_);
    Eigen::Vector3d p_G;
    if (triangulate(views, triangulation_, p_G) != TriangulationResult::kOk) {
      ++stats.triangulation_failed;
      return false;
    }
    f.p_G = p_G;
    f.initialized = true;
  }
  FeatureJacobian fj;
  if (!featureJacobian(f, x, clone_ids, T_C1_C0_, config_.observability_constraint, g_G_, fj)) {
    ++stats.triangulation_failed;
    return false;
  }
  ++stats.candidates;
  const int dof = static_cast<int>(fj.r.size());
  const double gamma = gate.mahalanobis(fj);
  if (!(gamma < chi2_(dof))) {
    ++stats.chi2_rejected;
    return false;
  }
  stats.max_nis_per_dof = std::max(stats.max_nis_per_dof, gamma / dof);
  stats.rows += dof;
  ++stats.used;
  out.push_back(std::move(fj));
  return true;
}

UpdateStats VisualUpdater::update(FilterState& x, const FrameTracks& tracks) {
  UpdateStats stats;
  std::vector<FeatureJacobian> jacobians;
  FeatureGate gate(x, sigma2_);
  FeatureMap& features = features_;
  const std::vector<uint64_t>& current_ids = tracks.ids;
  // 1. Finished tracks, on every clone still in the window.
  std::vector<uint64_t> finished;
  for (auto& [id, f] : features) {
    if (std::binary_search(current_ids.begin(), current_ids.end(), id)) continue;
    finished.push_back(id);
    std::vector<int64_t> clone_ids;
    for (const auto& kv : f.observations)
      if (x.clones.count(kv.first)) clone_ids.push_back(kv.first);
    if (static_cast<int>(clone_ids.size()) < config_.min_track_length) continue;
    gateFeature(f, x, clone_ids, gate, jacobians, stats);
  }
  for (const uint64_t id : finished) features.erase(id);

  // 2. Redundant clones, when the window is full.
  std::vector<int64_t> remove;
  if (static_cast<int>(x.clones.size()) > config_.max_clones)
    remove = findRedundantClones(x, tracks.tracking_rate, config_);
  for (auto& [id, f] : features) {
    if (remove.empty()) break;
    std::vector<int64_t> involved;
    for (const int64_t t : remove)
      if (f.observations.count(t)) involved.push_back(t);
    if (involved.size() < 2) continue;  // one view of a feature says nothing on its own
    gateFeature(f, x, involved, gate, jacobians, stats);
  }

  if (!jacobians.empty()) visualUpdate(x, jacobians, sigma2_);

  if (!remove.empty()) {
    for (auto it = features.begin(); it != features.end();) {
      for (const int64_t t : remove) it->second.observations.erase(t);
      if (it->second.observations.empty())
        it = features.erase(it);
      else
        ++it;
    }
    for (const int64_t t : remove) removeClone(x, t);
  }
  return stats;
}

}  // namespace lmsckf::msckf

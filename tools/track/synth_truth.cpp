#include "synth_truth.h"

#include <algorithm>

namespace lmsckf::track {

SynthTruthChecker::SynthTruthChecker(const synth::SynthConfig& config, double threshold_px)
    : world_(std::make_unique<synth::SyntheticWorld>(config)), threshold_px_(threshold_px) {}

TruthFrameStats SynthTruthChecker::check(const FeatureFrame& frame) {
  TruthFrameStats s;
  const auto& stamps = world_->frameStamps();
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), frame.t_ns);
  if (it != stamps.end() && *it == frame.t_ns) s.light = world_->illumination(size_t(it - stamps.begin()));
  const double t_s = world_->toSeconds(frame.t_ns);
  const Eigen::Isometry3d T_C0_W = world_->T_W_C(0, t_s).inverse();
  const Eigen::Isometry3d T_C1_W = world_->T_W_C(1, t_s).inverse();
  const StereoCalibration& c = world_->calibration();
  for (const FeatureObservation& o : frame.features) {
    auto lm = landmarks_.find(o.id);
    if (lm == landmarks_.end()) lm = landmarks_.emplace(o.id, world_->landmarkAt(0, o.uv0_px, frame.t_ns)).first;
    if (!lm->second) continue;
    const Eigen::Vector3d& p_W = *lm->second;
    if (o.age >= 2) {
      const auto uv = c.cam0.model.project(T_C0_W * p_W);
      ++s.observations;
      if (!uv || (*uv - o.uv0_px).norm() > threshold_px_) ++s.bad_cam0;
    }
    if (o.has_cam1) {
      const auto uv = c.cam1.model.project(T_C1_W * p_W);
      ++s.stereo;
      if (!uv || (*uv - o.uv1_px).norm() > threshold_px_) ++s.bad_cam1;
    }
  }
  return s;
}

}  // namespace lmsckf::track

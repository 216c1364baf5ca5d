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
    double e0 = -1.0, e1 = -1.0;
    if (o.age >= 2) {
      const auto uv = c.cam0.model.project(T_C0_W * p_W);
      e0 = uv ? (*uv - o.uv0_px).norm() : 1e9;
      ++s.observations;
      if (e0 > threshold_px_) ++s.bad_cam0;
    }
    if (o.has_cam1) {
      const auto uv = c.cam1.model.project(T_C1_W * p_W);
      e1 = uv ? (*uv - o.uv1_px).norm() : 1e9;
      ++s.stereo;
      if (e1 > threshold_px_) ++s.bad_cam1;
    }
    if (dump_)
      *dump_ << frame.t_ns << ',' << o.id << ',' << o.age << ',' << o.uv0_px.x() << ',' << o.uv0_px.y() << ',' << e0
             << ',' << e1 << '\n';
  }
  return s;
}

}  // namespace lmsckf::track

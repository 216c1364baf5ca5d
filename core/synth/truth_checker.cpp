#include "synth/truth_checker.h"

#include <algorithm>
#include <cmath>

namespace lmsckf::synth {

SynthTruthChecker::SynthTruthChecker(const SynthConfig& config, double threshold_px)
    : world_(std::make_unique<SyntheticWorld>(config)), threshold_px_(threshold_px) {}

bool SynthTruthChecker::isOcclusionBoundary(const Eigen::Vector2d& uv_px, int64_t t_ns) const {
  const Eigen::Isometry3d T_W_C0 = world_->T_W_C(0, world_->captureSeconds(t_ns));
  const Eigen::Isometry3d T_C0_W = T_W_C0.inverse();
  const CameraModel& m = world_->calibration().cam0.model;
  // Inverse depth, not depth: it is affine in the (undistorted) image for a
  // plane, so the midpoint test below is exact for a slanted floor too.
  auto inverseDepth = [&](const Eigen::Vector2d& uv) {
    SceneHit hit;
    if (!world_->scene().intersect(T_W_C0.translation(), T_W_C0.linear() * m.unproject(uv).normalized(), hit))
      return 0.0;  // no hit = infinitely far (the room is closed, so this does not happen)
    const double z = (T_C0_W * hit.p_W).z();
    return z > 0.0 ? 1.0 / z : 0.0;
  };
  const double w_c = inverseDepth(uv_px);
  if (!(w_c > 0.0)) return true;
  double w_lo = w_c, w_hi = w_c;
  bool off_plane = false;
  for (const double r : {0.5 * kOcclusionRadiusPx, kOcclusionRadiusPx}) {
    for (int k = 0; k < 4; ++k) {
      const double a = k * M_PI / 4.0;
      const Eigen::Vector2d d(r * std::cos(a), r * std::sin(a));
      const double w_a = inverseDepth(uv_px + d), w_b = inverseDepth(uv_px - d);
      w_lo = std::min({w_lo, w_a, w_b});
      w_hi = std::max({w_hi, w_a, w_b});
      if (std::abs(0.5 * (w_a + w_b) - w_c) > 0.02 * w_c) off_plane = true;
    }
  }
  return off_plane && w_hi > 1.03 * w_lo;
}

TruthFrameStats SynthTruthChecker::check(const FeatureFrame& frame) {
  TruthFrameStats s;
  const auto& stamps = world_->frameStamps();
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), frame.t_ns);
  if (it != stamps.end() && *it == frame.t_ns) s.light = world_->illumination(size_t(it - stamps.begin()));
  const double t_s = world_->captureSeconds(frame.t_ns);
  const Eigen::Isometry3d T_C0_W = world_->T_W_C(0, t_s).inverse();
  const Eigen::Isometry3d T_C1_W = world_->T_W_C(1, t_s).inverse();
  const StereoCalibration& c = world_->calibration();
  for (const FeatureObservation& o : frame.features) {
    auto lm = landmarks_.find(o.id);
    if (lm == landmarks_.end()) {
      Landmark l;
      l.p_W = world_->landmarkAt(0, o.uv0_px, frame.t_ns);
      l.occlusion = l.p_W && isOcclusionBoundary(o.uv0_px, frame.t_ns);
      if (l.occlusion) {
        // The point is on the first pixel's ray; only its depth is in doubt:
        // the depths of the surfaces hit around the pixel.
        const Eigen::Isometry3d T_W_C0 = T_C0_W.inverse();
        const Eigen::Vector3d bearing = c.cam0.model.unproject(o.uv0_px);
        const Eigen::Vector3d ray = bearing / bearing.z();
        l.candidates.push_back(*l.p_W);
        for (const double r : {0.5 * kOcclusionRadiusPx, kOcclusionRadiusPx})
          for (int k = 0; k < 8; ++k) {
            const double a = k * M_PI / 4.0;
            const auto p = world_->landmarkAt(0, o.uv0_px + r * Eigen::Vector2d(std::cos(a), std::sin(a)), frame.t_ns);
            if (!p) continue;
            const double z = (T_C0_W * *p).z();
            if (z > 0.0) l.candidates.push_back(T_W_C0 * (z * ray));
          }
        l.sse.assign(l.candidates.size(), 0.0);
      }
      lm = landmarks_.emplace(o.id, l).first;
    }
    if (!lm->second.p_W) continue;
    Landmark& L = lm->second;
    const bool occl = L.occlusion;
    auto err0 = [&](const Eigen::Vector3d& p) {
      const auto uv = c.cam0.model.project(T_C0_W * p);
      return uv ? (*uv - o.uv0_px).norm() : 1e9;
    };
    auto err1 = [&](const Eigen::Vector3d& p) {
      const auto uv = c.cam1.model.project(T_C1_W * p);
      return uv ? (*uv - o.uv1_px).norm() : 1e9;
    };
    // The landmark: the first pixel's ray, or for an occlusion-boundary track
    // the candidate surface point that fits it best so far (this frame included).
    size_t best = 0;
    if (occl) {
      for (size_t k = 0; k < L.candidates.size(); ++k) {
        const double a = o.age >= 2 ? std::min(err0(L.candidates[k]), 10.0) : 0.0;
        const double b = o.has_cam1 ? std::min(err1(L.candidates[k]), 10.0) : 0.0;
        L.sse[k] += a * a + b * b;
        if (L.sse[k] < L.sse[best]) best = k;
      }
    }
    const Eigen::Vector3d p_W = occl ? L.candidates[best] : *L.p_W;
    double e0 = -1.0, e1 = -1.0, e1_now = -1.0, e0_ray = -1.0, e1_ray = -1.0;
    if (o.age >= 2) {
      e0 = err0(p_W);
      e0_ray = err0(*L.p_W);
      ++s.observations;
      s.occl_observations += occl;
      if (e0 > threshold_px_) {
        ++s.bad_cam0;
        s.occl_bad_cam0 += occl;
      }
      s.bad_cam0_birth_ray += e0_ray > threshold_px_;
    }
    if (o.has_cam1) {
      e1 = err1(p_W);
      e1_ray = err1(*L.p_W);
      ++s.stereo;
      s.occl_stereo += occl;
      if (e1 > threshold_px_) {
        ++s.bad_cam1;
        s.occl_bad_cam1 += occl;
      }
      s.bad_cam1_birth_ray += e1_ray > threshold_px_;
      const std::optional<Eigen::Vector3d> p_now = world_->landmarkAt(0, o.uv0_px, frame.t_ns);
      const auto uv_now = p_now ? c.cam1.model.project(T_C1_W * *p_now) : std::nullopt;
      e1_now = uv_now ? (*uv_now - o.uv1_px).norm() : 1e9;
      if (e1_now > threshold_px_) ++s.bad_cam1_now;
    }
    for (const double e : {e0, e1})
      if (e >= 0.0) {
        ++L.n_err;
        L.sum_sq_err += e * e;
        L.max_err = std::max(L.max_err, e);
      }
    if (dump_)
      *dump_ << frame.t_ns << ',' << o.id << ',' << o.age << ',' << o.uv0_px.x() << ',' << o.uv0_px.y() << ','
             << (o.has_cam1 ? o.uv1_px.x() : -1.0) << ',' << (o.has_cam1 ? o.uv1_px.y() : -1.0) << ',' << e0 << ','
             << e1 << ',' << e1_now << ',' << int(occl) << ',' << e0_ray << ',' << e1_ray << '\n';
  }
  return s;
}

TruthTrackSummary SynthTruthChecker::trackSummary() const {
  TruthTrackSummary t;
  for (const auto& [id, l] : landmarks_) {
    if (l.n_err < 2) continue;
    ++t.tracks;
    t.rms_bad += std::sqrt(l.sum_sq_err / l.n_err) > threshold_px_;
    t.any_bad += l.max_err > threshold_px_;
  }
  return t;
}

}  // namespace lmsckf::synth

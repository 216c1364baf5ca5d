#include "track/phase_landmarks.h"

namespace lmsckf::track {

LandmarkCheckOptions LandmarkPhase::options(const LandmarkCheckConfig& config) {
  LandmarkCheckOptions o;
  o.gate_cam0_px = config.gate_cam0_px;
  o.gate_cam1_px = config.gate_cam1_px;
  o.min_landmarks = config.min_count;
  return o;
}

LandmarkPhase::LandmarkPhase(const StereoCalibration& calibration, const TrackerConfig& config)
    : check_(calibration.T_C1_C0().rotation(), calibration.T_C1_C0().translation(), calibration.cam0.model.fu(),
             calibration.cam1.model.fu(), options(config.landmark_check)) {}

void LandmarkPhase::run(FrameContext& ctx) {
  std::vector<Track>& tracks = ctx.tracks;
  TrackerStats& stats = ctx.stats;
  obs_.resize(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i) {
    const Track& t = tracks[i];
    LandmarkObservation& o = obs_[i];
    o.id = t.id;
    o.xy0 = t.xy0;
    o.has_cam1 = t.has_cam1;
    o.xy1 = t.xy1;
    o.depth_m = t.has_cam1 ? t.depth_m : 0.0;
  }
  const LandmarkCheckResult r = check_.process(ctx.prior.R_C0cur_C0prev, ctx.prior.valid, obs_);
  stats.landmark_pose_trusted = r.pose_trusted;
  stats.landmark_count = r.landmarks_used;
  stats.landmark_residual_px_median = r.median_residual_px;
  size_t out = 0;
  for (size_t i = 0; i < tracks.size(); ++i) {
    const LandmarkVerdict& v = r.verdicts[i];
    Track& t = tracks[i];
    if (!v.cam0_consistent) {
      ++stats.rejected_landmark_cam0;
      stats.stereo_matched -= int(t.has_cam1);
      continue;
    }
    if (!v.cam1_consistent) {
      ++stats.rejected_landmark_cam1;
      --stats.stereo_matched;
      t.has_cam1 = false;
      // The next stereo match starts from the landmark's depth, not from a
      // far seed that can land on the look-alike again.
      t.depth_m = v.predicted_depth_m;
    }
    if (out != i) tracks[out] = std::move(t);
    ++out;
  }
  tracks.resize(out);
}

}  // namespace lmsckf::track

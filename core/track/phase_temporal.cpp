#include "track/phase_temporal.h"

#include <algorithm>
#include <cmath>

#include "common/statistics.h"
#include "track/temporal_ransac.h"

namespace lmsckf::track {

namespace {

/// Predicted pixel of a bearing rotated into the current camera: undistort
/// (already done: x_prev is normalized) -> rotate -> distort.
cv::Point2f predictPixel(const CameraModel& model, const Eigen::Matrix3d& R_cur_prev, const Eigen::Vector2d& x_prev,
                         const cv::Point2f& fallback) {
  const Eigen::Vector3d b = R_cur_prev * x_prev.homogeneous();
  if (b.z() < 0.1) return fallback;
  const Eigen::Vector2d uv = model.normalizedToPixel(b.head<2>() / b.z());
  if (!uv.allFinite()) return fallback;
  return toCv(uv);
}

}  // namespace

TemporalPhase::TemporalPhase(const StereoCalibration& calibration, const TrackerConfig& config)
    : model0_(calibration.cam0.model),
      config_(config),
      klt_(config),
      zncc_{config.zncc_noise_aware, config.zncc_noise_min_factor},
      R_C0_I_(calibration.T_C0_I().rotation()),
      R_C1_I_(calibration.T_C1_I().rotation()) {}

RotationPrior TemporalPhase::rotationPrior(const GyroIntegrator& gyro, int64_t prev_t_ns, int64_t t_ns,
                                           TrackerStats& stats) const {
  // R_Cprev_Ccur = R_C_I R_Iprev_Icur R_C_I^T (the rotation moves with the
  // rigid camera-IMU mount).
  RotationPrior p;
  const std::optional<Eigen::Matrix3d> R_Iprev_Icur = gyro.integrate(prev_t_ns, t_ns);
  p.valid = R_Iprev_Icur.has_value();
  stats.prior_used = p.valid;
  stats.imu_gap = !p.valid;
  if (p.valid) {
    p.R_C0cur_C0prev = (R_C0_I_ * *R_Iprev_Icur * R_C0_I_.transpose()).transpose();
    p.R_C1cur_C1prev = (R_C1_I_ * *R_Iprev_Icur * R_C1_I_.transpose()).transpose();
    stats.prior_rotation_deg = Eigen::AngleAxisd(p.R_C0cur_C0prev).angle() * 180.0 / M_PI;
  }
  return p;
}

void TemporalPhase::run(const PreviousFrame& prev_frame, FrameContext& ctx, std::mt19937& rng) {
  const std::vector<Track>& prev = prev_frame.tracks;
  TrackerStats& stats = ctx.stats;
  stats.tracks_in = int(prev.size());
  ctx.tracks.clear();
  if (prev.empty()) return;

  // Gain compensation: the whole image got brighter or darker (a light ramp,
  // auto-exposure); KLT's SSD would pull the patch towards whatever matches
  // the new brightness, so the previous image is rescaled to the current gain.
  const std::vector<cv::Mat>* prev_pyr = &prev_frame.pyr0;
  double prev_noise_var = prev_frame.noise_var0;  // of the previous image as the checks see it
  if (config_.klt_gain_compensation && prev_frame.mean_grey0 > 1.0 && ctx.mean_grey0 > 1.0) {
    const double gain = ctx.mean_grey0 / prev_frame.mean_grey0;
    if (std::abs(gain - 1.0) > 0.02) {
      cv::Mat scaled;
      prev_frame.pyr0[0].convertTo(scaled, -1, gain, 0.0);
      klt_.buildPyramid(scaled, gain_pyr0_, true);
      prev_pyr = &gain_pyr0_;
      prev_noise_var = prev_frame.noise_var0 * gain * gain;
      stats.gain_compensated = true;
    }
  }

  const bool prior = ctx.prior.valid;
  std::vector<cv::Point2f> p_prev(prev.size()), p_cur(prev.size()), p_pred(prev.size());
  for (size_t i = 0; i < prev.size(); ++i) {
    p_prev[i] = prev[i].uv0;
    p_pred[i] = prior ? predictPixel(model0_, ctx.prior.R_C0cur_C0prev, prev[i].xy0, prev[i].uv0) : prev[i].uv0;
    p_cur[i] = p_pred[i];
  }
  // Gyro-seeded on a few levels first; what that loses, or what fails the
  // forward-backward check, once more through the whole pyramid from the seed.
  std::vector<size_t> all(prev.size());
  for (size_t i = 0; i < prev.size(); ++i) all[i] = i;
  const int levels = std::min(config_.klt_temporal_levels, klt_.fullLevels());
  std::vector<uint8_t> result = forwardBackward(*prev_pyr, ctx, p_prev, p_cur, all, levels);
  if (levels < klt_.fullLevels()) {
    std::vector<size_t> retry;
    for (size_t i = 0; i < prev.size(); ++i)
      if (result[i] != 0) {
        retry.push_back(i);
        p_cur[i] = p_pred[i];
      }
    const std::vector<uint8_t> again = forwardBackward(*prev_pyr, ctx, p_prev, p_cur, retry, klt_.fullLevels());
    for (size_t k = 0; k < retry.size(); ++k) result[retry[k]] = again[k];
  }
  std::vector<size_t> keep;
  keep.reserve(prev.size());
  for (size_t i = 0; i < prev.size(); ++i) {
    if (result[i] == 0)
      keep.push_back(i);
    else if (result[i] == 1)
      ++stats.lost_klt;
    else
      ++stats.rejected_forward_backward;
  }

  // Undistort, then the temporal geometric test on cam0.
  std::vector<Eigen::Vector2d> x_prev(keep.size()), x_cur(keep.size());
  for (size_t k = 0; k < keep.size(); ++k) {
    x_prev[k] = prev[keep[k]].xy0;
    x_cur[k] = model0_.pixelToNormalized(toEigen(p_cur[keep[k]]));
  }
  const std::vector<uint8_t> inlier =
      temporalInliers(x_prev, x_cur, ctx.prior.R_C0cur_C0prev, prior, model0_.fu(), config_.ransac, rng);
  std::vector<double> pred_err;
  pred_err.reserve(keep.size());
  std::vector<size_t> prev_index;
  prev_index.reserve(keep.size());
  for (size_t k = 0; k < keep.size(); ++k) {
    if (!inlier[k]) {
      ++stats.rejected_ransac_cam0;
      continue;
    }
    const size_t i = keep[k];
    Track t = prev[i];
    t.uv0 = p_cur[i];
    t.xy0 = x_cur[k];
    t.age = prev[i].age + 1;
    const cv::Point2f d = p_cur[i] - p_pred[i];
    pred_err.push_back(std::hypot(d.x, d.y));
    ctx.tracks.push_back(t);
    prev_index.push_back(i);
  }
  checkAppearance(p_prev, (*prev_pyr)[0], prev_noise_var, prev_index, ctx);
  stats.tracked = int(ctx.tracks.size());
  stats.prediction_error_px_median = upperMedian(pred_err).value_or(-1.0);
}

std::vector<uint8_t> TemporalPhase::forwardBackward(const std::vector<cv::Mat>& prev_pyr, const FrameContext& ctx,
                                                    const std::vector<cv::Point2f>& p_prev,
                                                    std::vector<cv::Point2f>& p_cur, const std::vector<size_t>& idx,
                                                    int max_level) const {
  std::vector<uint8_t> result(idx.size(), 1);
  if (idx.empty()) return result;
  std::vector<cv::Point2f> from(idx.size()), to(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    from[k] = p_prev[idx[k]];
    to[k] = p_cur[idx[k]];
  }
  std::vector<uchar> status;
  klt_.track(prev_pyr, ctx.pyr0, from, to, status, max_level);
  const cv::Mat& img0 = ctx.pyr0[0];
  std::vector<size_t> fwd;  // entries of idx that KLT kept in the image
  fwd.reserve(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    p_cur[idx[k]] = to[k];
    if (status[k] && inImage(to[k], img0, config_.track_border_px)) {
      fwd.push_back(k);
      result[k] = 0;
    }
  }
  if (!config_.forward_backward_check || fwd.empty()) return result;
  std::vector<cv::Point2f> cur(fwd.size()), back(fwd.size());
  for (size_t j = 0; j < fwd.size(); ++j) {
    cur[j] = to[fwd[j]];
    back[j] = from[fwd[j]];
  }
  std::vector<uchar> st2;
  // Seeded at the original position, a correct track returns within a pixel:
  // one pyramid level suffices, and a wrong one fails to come back anyway.
  klt_.track(ctx.pyr0, prev_pyr, cur, back, st2, klt_.refineLevels());
  const double thr2 = config_.forward_backward_px * config_.forward_backward_px;
  for (size_t j = 0; j < fwd.size(); ++j) {
    const cv::Point2f d = back[j] - from[fwd[j]];
    if (!(st2[j] && double(d.x) * d.x + double(d.y) * d.y <= thr2)) result[fwd[j]] = 2;
  }
  return result;
}

void TemporalPhase::checkAppearance(const std::vector<cv::Point2f>& p_prev, const cv::Mat& prev_img,
                                    double prev_noise_var, const std::vector<size_t>& prev_index, FrameContext& ctx) {
  if (!(config_.temporal_min_zncc > 0.0) && !(config_.birth_min_zncc > 0.0) && !config_.birth_align) return;
  std::vector<Track>& cur = ctx.tracks;
  TrackerStats& stats = ctx.stats;
  std::vector<double> drift;
  const int r = config_.patch_window_px / 2, n = (2 * r + 1) * (2 * r + 1);
  patch_a_.resize(size_t(n));
  patch_b_.resize(size_t(n));
  const cv::Mat& img = ctx.pyr0[0];
  size_t out = 0;
  for (size_t j = 0; j < cur.size(); ++j) {
    bool ok = true;
    // A patch that does not fit (near the border) cannot be judged: kept.
    if (samplePatch(img, cur[j].uv0, r, patch_b_.data())) {
      const double noise_b = patchNoiseVar(ctx.noise_var0, cur[j].uv0, ctx.patch_noise_var);
      const cv::Point2f& q = p_prev[prev_index[j]];
      if (config_.temporal_min_zncc > 0.0 && samplePatch(prev_img, q, r, patch_a_.data()))
        ok = zncc_.accepts(patch_a_.data(), patch_b_.data(), n, config_.temporal_min_zncc,
                           patchNoiseVar(prev_noise_var, q, ctx.patch_noise_var), noise_b);
      const BirthPatch* birth = cur[j].birth_patch.get();
      if (ok && config_.birth_min_zncc > 0.0 && birth && int(birth->values.size()) == n)
        ok = zncc_.accepts(birth->values.data(), patch_b_.data(), n, config_.birth_min_zncc,
                           std::max(birth->noise_var, ctx.patch_noise_var), noise_b);
      // The (cheaper) ZNCC first; alignment only for tracks that passed it.
      if (ok && config_.birth_align && birth && birth->has_align) {
        const AlignResult a =
            alignToTemplate(img, birth->align, cur[j].uv0, 6, 0.05, 2.0 * config_.birth_max_drift_px, &patch_a_);
        const double d = std::hypot(a.p.x - cur[j].uv0.x, a.p.y - cur[j].uv0.y);
        if (!a.converged || !(d <= config_.birth_max_drift_px)) {
          ++stats.rejected_birth_drift;
          continue;
        }
        drift.push_back(d);
        if (config_.birth_align_correct && d > 0.0 && inImage(a.p, img, config_.track_border_px)) {
          cur[j].uv0 = a.p;
          cur[j].xy0 = model0_.pixelToNormalized(toEigen(a.p));
        }
      }
    }
    if (!ok) {
      ++stats.rejected_zncc_temporal;
      continue;
    }
    if (out != j) cur[out] = std::move(cur[j]);
    ++out;
  }
  cur.resize(out);
  stats.birth_drift_px_median = upperMedian(drift).value_or(-1.0);
}

}  // namespace lmsckf::track

#include "track/stereo_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/video/tracking.hpp>

#include "common/error.h"
#include "track/grid_detector.h"
#include "common/image_noise.h"
#include "track/median.h"
#include "track/patch_ncc.h"
#include "track/stereo_geometry.h"
#include "track/two_point_ransac.h"

namespace lmsckf::track {

namespace {

double msSince(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

Eigen::Vector2d toEigen(const cv::Point2f& p) {
  return Eigen::Vector2d(p.x, p.y);
}
cv::Point2f toCv(const Eigen::Vector2d& p) {
  return cv::Point2f(float(p.x()), float(p.y()));
}

bool inImage(const cv::Point2f& p, const cv::Mat& img, int border) {
  return p.x >= border && p.y >= border && p.x <= img.cols - 1 - border && p.y <= img.rows - 1 - border &&
         std::isfinite(p.x) && std::isfinite(p.y);
}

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

StereoTracker::StereoTracker(const StereoCalibration& calibration, const TrackerConfig& config)
    : calib_(calibration), config_(config), gyro_(config.imu_buffer_size, config.imu_max_gap_s) {
  config_.validate();
  for (const CameraCalibration* c : {&calib_.cam0, &calib_.cam1}) {
    if (c->model.width() <= 0 || c->model.height() <= 0 || !(c->model.fu() > 0.0) || !(c->model.fv() > 0.0))
      throw InputError("calibration", c->name + ": image size and focal lengths must be positive");
  }
  win_ = cv::Size(config_.klt_window_px, config_.klt_window_px);
  term_ = cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, config_.klt_max_iterations,
                           config_.klt_epsilon);
  R_C0_I_ = calib_.T_C0_I().rotation();
  R_C1_I_ = calib_.T_C1_I().rotation();
  const Eigen::Isometry3d T_C1_C0 = calib_.T_C1_C0();
  R_C1_C0_ = T_C1_C0.rotation();
  t_C1_C0_ = T_C1_C0.translation();
  E_ = essentialMatrix(R_C1_C0_, t_C1_C0_);
  if (config_.landmark_check) {
    LandmarkCheckOptions o;
    o.gate_cam0_px = config_.landmark_gate_cam0_px;
    o.gate_cam1_px = config_.landmark_gate_cam1_px;
    o.min_landmarks = config_.landmark_min_count;
    landmark_check_.emplace(R_C1_C0_, t_C1_C0_, calib_.cam0.model.fu(), calib_.cam1.model.fu(), o);
  }
}

void StereoTracker::addImu(const ImuSample& sample) {
  gyro_.add(sample);
}

void StereoTracker::setGyroBias(const GyroBiasEstimate& bias) {
  if (!bias.valid) return;
  if (!bias.bias_radps.allFinite()) throw InputError("gyro_bias", "bias estimate is not finite");
  gyro_.setBias(bias.bias_radps);
}

void StereoTracker::reset() {
  has_prev_ = false;
  tracks_.clear();
  prev_pyr0_.clear();
  blocked_.clear();
  if (landmark_check_) landmark_check_->reset();
}

void StereoTracker::checkImage(const cv::Mat& img, const CameraModel& model, const char* which, int64_t t_ns) const {
  const std::string src = std::string("stereo images t_ns=") + std::to_string(t_ns);
  if (img.empty()) throw InputError(src, std::string(which) + " image is empty");
  if (img.type() != CV_8UC1) throw InputError(src, std::string(which) + " image must be mono8 (CV_8UC1)");
  if (img.cols != model.width() || img.rows != model.height())
    throw InputError(src, std::string(which) + " image is " + std::to_string(img.cols) + "x" +
                              std::to_string(img.rows) + ", calibration says " + std::to_string(model.width()) + "x" +
                              std::to_string(model.height()));
}

void StereoTracker::buildPyramid(const cv::Mat& img, std::vector<cv::Mat>& pyr, bool with_derivatives) const {
  cv::buildOpticalFlowPyramid(img, pyr, win_, config_.pyramid_levels, with_derivatives, cv::BORDER_REFLECT_101,
                              cv::BORDER_CONSTANT, true);
}

void StereoTracker::rejectWithFundamental(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b,
                                          std::vector<uint8_t>& inlier) const {
  inlier.assign(a.size(), 1);
  if (a.size() < 8) return;
  cv::Mat mask;
  const cv::Mat F = cv::findFundamentalMat(a, b, cv::FM_RANSAC, config_.ransac_threshold_px, 0.99, mask);
  if (F.empty() || mask.empty()) return;
  for (size_t i = 0; i < a.size(); ++i) inlier[i] = mask.at<uchar>(int(i)) != 0;
}

void StereoTracker::trackTemporal(const std::vector<Track>& prev, int64_t t_ns, std::vector<Track>& cur) {
  const CameraModel& m0 = calib_.cam0.model;
  stats_.tracks_in = int(prev.size());
  // Gyro prior, R_Cprev_Ccur = R_C_I R_Iprev_Icur R_C_I^T (the rotation moves
  // with the rigid camera-IMU mount).
  const std::optional<Eigen::Matrix3d> R_Iprev_Icur = gyro_.integrate(prev_t_ns_, t_ns);
  prior_ = R_Iprev_Icur.has_value();
  stats_.prior_used = prior_;
  stats_.imu_gap = !prior_;
  if (prior_) {
    R_C0cur_C0prev_ = (R_C0_I_ * *R_Iprev_Icur * R_C0_I_.transpose()).transpose();
    R_C1cur_C1prev_ = (R_C1_I_ * *R_Iprev_Icur * R_C1_I_.transpose()).transpose();
    stats_.prior_rotation_deg = Eigen::AngleAxisd(R_C0cur_C0prev_).angle() * 180.0 / M_PI;
  } else {
    R_C0cur_C0prev_.setIdentity();
    R_C1cur_C1prev_.setIdentity();
  }
  cur.clear();
  if (prev.empty()) return;

  // Gain compensation: the whole image got brighter or darker (a light ramp,
  // auto-exposure); KLT's SSD would pull the patch towards whatever matches
  // the new brightness, so the previous image is rescaled to the current gain.
  const std::vector<cv::Mat>* prev_pyr = &prev_pyr0_;
  prev_img_noise_var_ = prev_noise_var0_;
  if (config_.klt_gain_compensation && prev_mean_grey_ > 1.0 && cur_mean_grey_ > 1.0) {
    const double gain = cur_mean_grey_ / prev_mean_grey_;
    if (std::abs(gain - 1.0) > 0.02) {
      cv::Mat scaled;
      prev_pyr0_[0].convertTo(scaled, -1, gain, 0.0);
      buildPyramid(scaled, gain_pyr0_, true);
      prev_pyr = &gain_pyr0_;
      prev_img_noise_var_ = prev_noise_var0_ * gain * gain;
      stats_.gain_compensated = true;
    }
  }

  std::vector<cv::Point2f> p_prev(prev.size()), p_cur(prev.size()), p_pred(prev.size());
  for (size_t i = 0; i < prev.size(); ++i) {
    p_prev[i] = prev[i].uv0;
    p_pred[i] = prior_ ? predictPixel(m0, R_C0cur_C0prev_, prev[i].xy0, prev[i].uv0) : prev[i].uv0;
    p_cur[i] = p_pred[i];
  }
  std::vector<uchar> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(*prev_pyr, pyr0_, p_prev, p_cur, status, err, win_, config_.pyramid_levels, term_,
                           cv::OPTFLOW_USE_INITIAL_FLOW, config_.klt_min_eig);
  const cv::Mat& img0 = pyr0_[0];
  std::vector<size_t> keep;
  keep.reserve(prev.size());
  for (size_t i = 0; i < prev.size(); ++i) {
    if (status[i] && inImage(p_cur[i], img0, config_.track_border_px))
      keep.push_back(i);
    else
      ++stats_.lost_klt;
  }

  if (config_.forward_backward_check && !keep.empty()) {
    std::vector<cv::Point2f> fwd(keep.size()), back(keep.size());
    for (size_t k = 0; k < keep.size(); ++k) {
      fwd[k] = p_cur[keep[k]];
      back[k] = p_prev[keep[k]];
    }
    std::vector<uchar> st2;
    // Seeded at the original position, a correct track returns within a pixel:
    // one pyramid level suffices, and a wrong one fails to come back anyway.
    cv::calcOpticalFlowPyrLK(pyr0_, *prev_pyr, fwd, back, st2, err, win_, std::min(1, config_.pyramid_levels), term_,
                             cv::OPTFLOW_USE_INITIAL_FLOW, config_.klt_min_eig);
    std::vector<size_t> kept2;
    kept2.reserve(keep.size());
    const double thr2 = config_.forward_backward_px * config_.forward_backward_px;
    for (size_t k = 0; k < keep.size(); ++k) {
      const cv::Point2f d = back[k] - p_prev[keep[k]];
      if (st2[k] && double(d.x) * d.x + double(d.y) * d.y <= thr2)
        kept2.push_back(keep[k]);
      else
        ++stats_.rejected_forward_backward;
    }
    keep.swap(kept2);
  }

  // Undistort, then the temporal geometric test on cam0.
  std::vector<Eigen::Vector2d> x_prev(keep.size()), x_cur(keep.size());
  for (size_t k = 0; k < keep.size(); ++k) {
    x_prev[k] = prev[keep[k]].xy0;
    x_cur[k] = m0.pixelToNormalized(toEigen(p_cur[keep[k]]));
  }
  std::vector<uint8_t> inlier(keep.size(), 1);
  TwoPointRansacOptions ro;
  ro.threshold_norm = config_.ransac_threshold_px / m0.fu();
  ro.static_motion_norm = config_.ransac_static_motion_px / m0.fu();
  ro.max_iterations = config_.ransac_max_iterations;
  ro.confidence = config_.ransac_confidence;
  if (keep.size() >= 3) {
    TwoPointRansacResult r = twoPointRansac(x_prev, x_cur, R_C0cur_C0prev_, ro, rng_);
    if (prior_ || r.static_motion) {
      inlier = r.inlier;
    } else {
      // No rotation prior and the camera moved: the rotation is unknown, so
      // fall back on a fundamental-matrix RANSAC (pinhole pixel scale).
      std::vector<cv::Point2f> a(keep.size()), b(keep.size());
      for (size_t k = 0; k < keep.size(); ++k) {
        a[k] = toCv(x_prev[k] * m0.fu());
        b[k] = toCv(x_cur[k] * m0.fu());
      }
      rejectWithFundamental(a, b, inlier);
    }
  }
  std::vector<double> pred_err;
  pred_err.reserve(keep.size());
  std::vector<size_t> prev_index;
  prev_index.reserve(keep.size());
  for (size_t k = 0; k < keep.size(); ++k) {
    if (!inlier[k]) {
      ++stats_.rejected_ransac_cam0;
      continue;
    }
    const size_t i = keep[k];
    Track t = prev[i];
    t.uv0 = p_cur[i];
    t.xy0 = x_cur[k];
    t.age = prev[i].age + 1;
    const cv::Point2f d = p_cur[i] - p_pred[i];
    pred_err.push_back(std::hypot(d.x, d.y));
    cur.push_back(t);
    prev_index.push_back(i);
  }
  checkTemporalAppearance(p_prev, (*prev_pyr)[0], cur, prev_index);
  stats_.tracked = int(cur.size());
  stats_.prediction_error_px_median = median(pred_err);
}

bool StereoTracker::patchesMatch(const float* a, const float* b, int n, double threshold, double noise_var_a,
                                 double noise_var_b) const {
  const ZnccResult z = znccWithVariances(a, b, n);
  if (!config_.zncc_noise_aware) return z.zncc >= threshold;
  return znccAccepts(z, threshold, noise_var_a, noise_var_b, config_.zncc_noise_min_factor);
}

double StereoTracker::meanGrey(const cv::Mat& img) {
  // Every 8th pixel of every 8th row: the gain, not the exact mean, is wanted.
  uint64_t sum = 0, n = 0;
  for (int v = 4; v < img.rows; v += 8) {
    const uint8_t* row = img.ptr<uint8_t>(v);
    for (int u = 4; u < img.cols; u += 8) sum += row[u], ++n;
  }
  return n > 0 ? double(sum) / double(n) : 0.0;
}

void StereoTracker::checkTemporalAppearance(const std::vector<cv::Point2f>& p_prev, const cv::Mat& prev_img,
                                            std::vector<Track>& cur, const std::vector<size_t>& prev_index) {
  if (!(config_.temporal_min_zncc > 0.0) && !(config_.birth_min_zncc > 0.0) && !config_.birth_align) return;
  std::vector<double> drift;
  const int r = config_.klt_window_px / 2, n = (2 * r + 1) * (2 * r + 1);
  patch_a_.resize(size_t(n));
  patch_b_.resize(size_t(n));
  const cv::Mat& img = pyr0_[0];
  size_t out = 0;
  for (size_t j = 0; j < cur.size(); ++j) {
    bool ok = true;
    // A patch that does not fit (near the border) cannot be judged: kept.
    if (samplePatch(img, cur[j].uv0, r, patch_b_.data())) {
      const double noise_b = noise_var0_ * bilinearNoiseGain(cur[j].uv0);
      const cv::Point2f& q = p_prev[prev_index[j]];
      if (config_.temporal_min_zncc > 0.0 && samplePatch(prev_img, q, r, patch_a_.data()))
        ok = patchesMatch(patch_a_.data(), patch_b_.data(), n, config_.temporal_min_zncc,
                          prev_img_noise_var_ * bilinearNoiseGain(q), noise_b);
      const BirthPatch* birth = cur[j].birth_patch.get();
      if (ok && config_.birth_min_zncc > 0.0 && birth && int(birth->values.size()) == n)
        ok = patchesMatch(birth->values.data(), patch_b_.data(), n, config_.birth_min_zncc, birth->noise_var, noise_b);
      // The (cheaper) ZNCC first; alignment only for tracks that passed it.
      if (ok && config_.birth_align && birth && birth->has_align) {
        const AlignResult a =
            alignToTemplate(img, birth->align, cur[j].uv0, 6, 0.05, 2.0 * config_.birth_max_drift_px, &patch_a_);
        const double d = std::hypot(a.p.x - cur[j].uv0.x, a.p.y - cur[j].uv0.y);
        if (!a.converged || !(d <= config_.birth_max_drift_px)) {
          ++stats_.rejected_birth_drift;
          continue;
        }
        drift.push_back(d);
        if (config_.birth_align_correct && d > 0.0 && inImage(a.p, img, config_.track_border_px)) {
          cur[j].uv0 = a.p;
          cur[j].xy0 = calib_.cam0.model.pixelToNormalized(toEigen(a.p));
        }
      }
    }
    if (!ok) {
      ++stats_.rejected_zncc_temporal;
      continue;
    }
    if (out != j) cur[out] = std::move(cur[j]);
    ++out;
  }
  cur.resize(out);
  stats_.birth_drift_px_median = median(drift);
}

void StereoTracker::pruneAndExpire(std::vector<Track>& tracks) {
  if (config_.max_track_age > 0) {
    const size_t before = tracks.size();
    tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                                [&](const Track& t) { return int(t.age) >= config_.max_track_age; }),
                 tracks.end());
    stats_.expired_age = int(before - tracks.size());
  }
  // Per-cell budget: the longest tracks stay (S-MSCKF pruneGridFeatures).
  const GridLayout grid(calib_.cam0.model.width(), calib_.cam0.model.height(), config_.grid_rows, config_.grid_cols);
  std::vector<std::vector<size_t>> cells(size_t(grid.cells()));
  for (size_t i = 0; i < tracks.size(); ++i) cells[size_t(grid.cellOf(tracks[i].uv0))].push_back(i);
  std::vector<uint8_t> drop(tracks.size(), 0);
  for (auto& c : cells) {
    if (int(c.size()) <= config_.grid_max_per_cell) continue;
    std::stable_sort(c.begin(), c.end(), [&](size_t a, size_t b) { return tracks[a].age > tracks[b].age; });
    for (size_t k = size_t(config_.grid_max_per_cell); k < c.size(); ++k) drop[c[k]] = 1;
  }
  std::vector<Track> kept;
  kept.reserve(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i)
    if (!drop[i]) kept.push_back(tracks[i]);
  if (int(kept.size()) > config_.max_features) {
    std::stable_sort(kept.begin(), kept.end(), [](const Track& a, const Track& b) { return a.age > b.age; });
    kept.resize(size_t(config_.max_features));
  }
  stats_.pruned_grid = int(tracks.size() - kept.size());
  tracks.swap(kept);
}

void StereoTracker::addNewFeatures(const cv::Mat& cam0, std::vector<Track>& tracks) {
  std::vector<cv::Point2f> existing(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i) existing[i] = tracks[i].uv0;
  std::vector<cv::Point2f> blocked;
  blocked_.erase(
      std::remove_if(blocked_.begin(), blocked_.end(),
                     [&](const auto& b) { return b.second + uint64_t(config_.detect_block_frames) <= frame_index_; }),
      blocked_.end());
  for (const auto& b : blocked_) blocked.push_back(b.first);
  const std::vector<cv::Point2f> pts = detectInGrid(cam0, existing, config_, nullptr, blocked);
  stats_.detected = int(pts.size());
  const int r = config_.klt_window_px / 2, side = 2 * r + 1;
  for (const cv::Point2f& p : pts) {
    Track t;
    t.age = 1;
    t.uv0 = p;
    t.xy0 = calib_.cam0.model.pixelToNormalized(toEigen(p));
    const bool keep_birth_patch = config_.birth_min_zncc > 0.0 || config_.birth_align;
    if (keep_birth_patch || (config_.new_min_signal_share > 0.0 && noise_var0_ > 0.0)) {
      auto patch = std::make_shared<BirthPatch>();
      patch->values.resize(size_t(side) * size_t(side));
      patch->noise_var = noise_var0_ * bilinearNoiseGain(p);
      if (samplePatch(cam0, p, r, patch->values.data())) {
        // A corner whose patch is mostly noise (a dark or enhanced-dark
        // frame) cannot be matched reliably in cam1 or followed: not born.
        if (config_.new_min_signal_share > 0.0 && noise_var0_ > 0.0) {
          const double var = patchVariance(patch->values.data(), side * side);
          if (!(var > 0.0 && 1.0 - patch->noise_var / var >= config_.new_min_signal_share)) {
            ++stats_.rejected_noisy_new;
            continue;
          }
        }
        if (config_.birth_align) patch->has_align = makeAlignTemplate(cam0, p, r, patch->align);
        if (keep_birth_patch) t.birth_patch = std::move(patch);
      }
    }
    tracks.push_back(t);
  }
}

void StereoTracker::matchStereo(std::vector<Track>& tracks, const std::vector<Track>& /*prev*/, bool has_cam1) {
  // The first `n_tracked` entries carry last frame's cam1 observation (for the
  // cam1 RANSAC); new features have id 0.
  const size_t n = tracks.size();
  std::vector<uint8_t> prev_has_cam1(n);
  std::vector<Eigen::Vector2d> prev_xy1(n);
  for (size_t i = 0; i < n; ++i) {
    prev_has_cam1[i] = tracks[i].id != 0 && tracks[i].has_cam1;
    prev_xy1[i] = tracks[i].xy1;
    tracks[i].has_cam1 = false;
  }
  if (!has_cam1 || n == 0) return;
  const CameraModel& m1 = calib_.cam1.model;

  // Seed: the previous depth when there is one (the point moved little in
  // depth since the last frame), else the configured depth or infinity
  // (rotation only), projected through cam1's model.
  // New features take the median depth of the tracks in their grid cell (the
  // scene's depth varies smoothly): a seed far from the true disparity lets
  // KLT lock onto a look-alike along the epipolar line in periodic texture.
  const GridLayout grid(calib_.cam0.model.width(), calib_.cam0.model.height(), config_.grid_rows, config_.grid_cols);
  std::vector<std::vector<double>> cell_depths(size_t(grid.cells()));
  std::vector<double> all_depths;
  for (size_t i = 0; i < n; ++i)
    if (tracks[i].depth_m > 0.0) {
      cell_depths[size_t(grid.cellOf(tracks[i].uv0))].push_back(tracks[i].depth_m);
      all_depths.push_back(tracks[i].depth_m);
    }
  std::vector<double> cell_seed(cell_depths.size(), config_.stereo_default_depth_m);
  const double global_seed = all_depths.size() >= 5 ? median(all_depths) : config_.stereo_default_depth_m;
  for (size_t c = 0; c < cell_depths.size(); ++c)
    cell_seed[c] = cell_depths[c].size() >= 2 ? median(cell_depths[c]) : global_seed;

  std::vector<cv::Point2f> p0(n), p1(n);
  for (size_t i = 0; i < n; ++i) {
    p0[i] = tracks[i].uv0;
    const double d = tracks[i].depth_m > 0.0 ? tracks[i].depth_m : cell_seed[size_t(grid.cellOf(tracks[i].uv0))];
    Eigen::Vector3d p_C1 = R_C1_C0_ * tracks[i].xy0.homogeneous();
    if (d > 0.0) p_C1 = d * p_C1 + t_C1_C0_;
    const std::optional<Eigen::Vector2d> uv = m1.project(p_C1);
    p1[i] = (uv && uv->allFinite()) ? toCv(*uv) : p0[i];
  }
  stats_.stereo_attempted = int(n);
  // Tracks with a depth from the last frame are seeded within a pixel or two:
  // one pyramid level is enough for them; the others get the full pyramid.
  std::vector<uchar> status(n, 0);
  std::vector<float> err;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<size_t> idx;
    std::vector<cv::Point2f> a, b;
    for (size_t i = 0; i < n; ++i)
      if ((tracks[i].depth_m > 0.0) == (pass == 0)) {
        idx.push_back(i);
        a.push_back(p0[i]);
        b.push_back(p1[i]);
      }
    if (idx.empty()) continue;
    std::vector<uchar> st;
    const int levels = pass == 0 ? std::min(1, config_.pyramid_levels) : config_.pyramid_levels;
    cv::calcOpticalFlowPyrLK(pyr0_, pyr1_, a, b, st, err, win_, levels, term_, cv::OPTFLOW_USE_INITIAL_FLOW,
                             config_.klt_min_eig);
    for (size_t k = 0; k < idx.size(); ++k) {
      status[idx[k]] = st[k];
      p1[idx[k]] = b[k];
    }
  }
  // Ambiguity test for new features: a second KLT seeded at the near end
  // (stereo_ambiguity_depth_m) must land on the same spot; in periodic
  // texture the two seeds converge to different look-alikes along the
  // epipolar line, which the epipolar test cannot see.
  std::vector<size_t> new_matched;  // new features (id 0) whose stereo KLT converged
  for (size_t i = 0; i < n; ++i)
    if (tracks[i].id == 0 && status[i]) new_matched.push_back(i);
  std::vector<uint8_t> ambiguous(n, 0);
  if (config_.stereo_ambiguity_depth_m > 0.0) {
    std::vector<size_t> fresh;
    std::vector<cv::Point2f> q0, q1;
    for (const size_t i : new_matched) {
      const Eigen::Vector3d p_C1 =
          config_.stereo_ambiguity_depth_m * (R_C1_C0_ * tracks[i].xy0.homogeneous()) + t_C1_C0_;
      const std::optional<Eigen::Vector2d> uv = m1.project(p_C1);
      if (!uv || !uv->allFinite()) continue;
      fresh.push_back(i);
      q0.push_back(p0[i]);
      q1.push_back(toCv(*uv));
    }
    if (!fresh.empty()) {
      std::vector<uchar> st2;
      cv::calcOpticalFlowPyrLK(pyr0_, pyr1_, q0, q1, st2, err, win_, config_.pyramid_levels, term_,
                               cv::OPTFLOW_USE_INITIAL_FLOW, config_.klt_min_eig);
      for (size_t k = 0; k < fresh.size(); ++k) {
        const cv::Point2f d = q1[k] - p1[fresh[k]];
        if (st2[k] && std::hypot(d.x, d.y) > config_.forward_backward_px) ambiguous[fresh[k]] = 1;
      }
    }
  }

  // Left-right check for new features: the cam1 match tracked back into cam0
  // must return to the corner. At an occlusion boundary the two views see
  // different backgrounds, and the way back lands elsewhere.
  std::vector<uint8_t> lr_fail(n, 0);
  if (config_.stereo_new_lr_check_px > 0.0 && !new_matched.empty()) {
    std::vector<cv::Point2f> q1, q0;
    for (const size_t i : new_matched) {
      q1.push_back(p1[i]);
      q0.push_back(p0[i]);
    }
    std::vector<uchar> st2;
    cv::calcOpticalFlowPyrLK(pyr1_, pyr0_, q1, q0, st2, err, win_, std::min(1, config_.pyramid_levels), term_,
                             cv::OPTFLOW_USE_INITIAL_FLOW, config_.klt_min_eig);
    for (size_t k = 0; k < new_matched.size(); ++k) {
      const cv::Point2f d = q0[k] - p0[new_matched[k]];
      if (!st2[k] || std::hypot(d.x, d.y) > config_.stereo_new_lr_check_px) lr_fail[new_matched[k]] = 1;
    }
  }

  const cv::Mat& img0 = pyr0_[0];
  const cv::Mat& img1 = pyr1_[0];
  const int zr = config_.klt_window_px / 2, zn = (2 * zr + 1) * (2 * zr + 1);
  patch_a_.resize(size_t(zn));
  patch_b_.resize(size_t(zn));
  std::vector<double> epi;
  epi.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (!status[i] || !inImage(p1[i], img1, config_.track_border_px)) {
      ++stats_.stereo_lost_klt;
      continue;
    }
    if (ambiguous[i] || lr_fail[i]) {
      ++stats_.rejected_ambiguous;
      continue;
    }
    const Eigen::Vector2d x1 = m1.pixelToNormalized(toEigen(p1[i]));
    const double e_px = epipolarDistance(E_, tracks[i].xy0, x1) * m1.fu();
    if (!(e_px <= config_.stereo_epipolar_px)) {
      ++stats_.rejected_epipolar;
      continue;
    }
    // Depth check: too close is an outlier; "behind" is accepted only within
    // one pixel of disparity noise of infinity (a far point), depth unknown.
    const std::optional<double> depth = triangulateDepth(R_C1_C0_, t_C1_C0_, tracks[i].xy0, x1);
    // Parallel rays (nullopt) are a point at infinity.
    const double disparity_px = depth ? m1.fu() * t_C1_C0_.norm() / *depth : 0.0;
    const bool far = !depth || (*depth < 0.0 && disparity_px > -1.0);
    if (!far && *depth < config_.stereo_min_depth_m) {
      ++stats_.rejected_depth;
      continue;
    }
    // Appearance: KLT minimises SSD from its seed and can settle on different
    // structure along the epipolar line (the epipolar test cannot see that);
    // the true match correlates at ~0.98, such false ones at ~0.5.
    if (config_.stereo_min_zncc > 0.0 && samplePatch(img0, p0[i], zr, patch_a_.data()) &&
        samplePatch(img1, p1[i], zr, patch_b_.data()) &&
        !patchesMatch(patch_a_.data(), patch_b_.data(), zn,
                      tracks[i].id == 0 ? std::max(config_.stereo_min_zncc, config_.stereo_new_min_zncc)
                                        : config_.stereo_min_zncc,
                      noise_var0_ * bilinearNoiseGain(p0[i]), noise_var1_ * bilinearNoiseGain(p1[i]))) {
      ++stats_.rejected_zncc_stereo;
      continue;
    }
    tracks[i].has_cam1 = true;
    tracks[i].uv1 = p1[i];
    tracks[i].xy1 = x1;
    tracks[i].depth_m = far ? 0.0 : *depth;
    epi.push_back(e_px);
  }

  // Temporal test on cam1 for tracks matched in both frames: a bad right
  // observation loses only its cam1 part (the cam0 track passed its own test).
  std::vector<size_t> both;
  for (size_t i = 0; i < n; ++i)
    if (prev_has_cam1[i] && tracks[i].has_cam1) both.push_back(i);
  if (both.size() >= 3) {
    std::vector<Eigen::Vector2d> a(both.size()), b(both.size());
    for (size_t k = 0; k < both.size(); ++k) {
      a[k] = prev_xy1[both[k]];
      b[k] = tracks[both[k]].xy1;
    }
    TwoPointRansacOptions ro;
    ro.threshold_norm = config_.ransac_threshold_px / m1.fu();
    ro.static_motion_norm = config_.ransac_static_motion_px / m1.fu();
    ro.max_iterations = config_.ransac_max_iterations;
    ro.confidence = config_.ransac_confidence;
    TwoPointRansacResult r = twoPointRansac(a, b, R_C1cur_C1prev_, ro, rng_);
    std::vector<uint8_t> inlier = r.inlier;
    if (!prior_ && !r.static_motion) {
      std::vector<cv::Point2f> pa(both.size()), pb(both.size());
      for (size_t k = 0; k < both.size(); ++k) {
        pa[k] = toCv(a[k] * m1.fu());
        pb[k] = toCv(b[k] * m1.fu());
      }
      rejectWithFundamental(pa, pb, inlier);
    }
    for (size_t k = 0; k < both.size(); ++k) {
      if (inlier[k]) continue;
      Track& t = tracks[both[k]];
      t.has_cam1 = false;
      t.depth_m = 0.0;
      ++stats_.rejected_ransac_cam1;
    }
  }
  epi.clear();
  for (const Track& t : tracks)
    if (t.has_cam1) epi.push_back(epipolarDistance(E_, t.xy0, t.xy1) * m1.fu());
  stats_.stereo_matched = int(epi.size());
  stats_.stereo_epipolar_px_median = median(epi);

  if (config_.detect_block_frames > 0)
    for (const Track& t : tracks)
      if (t.id == 0 && !t.has_cam1) blocked_.emplace_back(t.uv0, frame_index_);
  if (config_.require_stereo_for_new) {
    tracks.erase(std::remove_if(tracks.begin(), tracks.end(), [](const Track& t) { return t.id == 0 && !t.has_cam1; }),
                 tracks.end());
  }
}

void StereoTracker::checkLandmarks(std::vector<Track>& tracks) {
  landmark_obs_.resize(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i) {
    const Track& t = tracks[i];
    LandmarkObservation& o = landmark_obs_[i];
    o.id = t.id;
    o.xy0 = t.xy0;
    o.has_cam1 = t.has_cam1;
    o.xy1 = t.xy1;
    o.depth_m = t.has_cam1 ? t.depth_m : 0.0;
  }
  const LandmarkCheckResult r = landmark_check_->process(R_C0cur_C0prev_, prior_ && has_prev_, landmark_obs_);
  stats_.landmark_pose_trusted = r.pose_trusted;
  stats_.landmark_count = r.landmarks_used;
  stats_.landmark_residual_px_median = r.median_residual_px;
  size_t out = 0;
  for (size_t i = 0; i < tracks.size(); ++i) {
    const LandmarkVerdict& v = r.verdicts[i];
    Track& t = tracks[i];
    if (!v.cam0_consistent) {
      ++stats_.rejected_landmark_cam0;
      stats_.stereo_matched -= int(t.has_cam1);
      continue;
    }
    if (!v.cam1_consistent) {
      ++stats_.rejected_landmark_cam1;
      --stats_.stereo_matched;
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

FeatureFrame StereoTracker::track(const StereoImages& images) {
  const auto t_start = std::chrono::steady_clock::now();
  checkImage(images.cam0, calib_.cam0.model, "cam0", images.t_ns);
  const bool has_cam1 = images.hasCam1();
  if (has_cam1) checkImage(images.cam1, calib_.cam1.model, "cam1", images.t_ns);
  if (has_prev_ && images.t_ns <= prev_t_ns_)
    throw InputError("stereo images t_ns=" + std::to_string(images.t_ns),
                     "stamp is not after the previous frame's (" + std::to_string(prev_t_ns_) + ")");

  stats_ = TrackerStats{};
  stats_.t_ns = images.t_ns;
  stats_.frame_index = frame_index_;
  stats_.has_cam1 = has_cam1;

  if (config_.klt_gain_compensation) cur_mean_grey_ = meanGrey(images.cam0);
  noise_var0_ = noise_var1_ = 0.0;
  if (config_.zncc_noise_aware) {
    stats_.noise_sigma_cam0 = noiseSigmaGrey(images.cam0);
    noise_var0_ = stats_.noise_sigma_cam0 * stats_.noise_sigma_cam0;
    if (has_cam1) {
      stats_.noise_sigma_cam1 = noiseSigmaGrey(images.cam1);
      noise_var1_ = stats_.noise_sigma_cam1 * stats_.noise_sigma_cam1;
    }
  }
  buildPyramid(images.cam0, pyr0_, true);  // source of temporal (next frame), stereo and backward KLT
  // cam1 is a KLT target, and a source only for the new features' left-right check.
  if (has_cam1) buildPyramid(images.cam1, pyr1_, config_.stereo_new_lr_check_px > 0.0);
  auto t_phase = std::chrono::steady_clock::now();
  stats_.time_pyramid_ms = std::chrono::duration<double, std::milli>(t_phase - t_start).count();

  std::vector<Track> tracks;
  if (has_prev_) {
    trackTemporal(tracks_, images.t_ns, tracks);
  } else {
    stats_.imu_gap = false;
    stats_.prior_used = false;
  }
  pruneAndExpire(tracks);
  stats_.time_temporal_ms = msSince(t_phase);
  addNewFeatures(images.cam0, tracks);
  stats_.time_detect_ms = msSince(t_phase);
  matchStereo(tracks, tracks_, has_cam1);
  stats_.time_stereo_ms = msSince(t_phase);
  int fresh = 0;
  for (Track& t : tracks)
    if (t.id == 0) {
      t.id = next_id_++;
      ++fresh;
    }
  stats_.new_features = fresh;
  if (landmark_check_) checkLandmarks(tracks);
  stats_.time_landmark_ms = msSince(t_phase);

  FeatureFrame out;
  out.t_ns = images.t_ns;
  out.features.reserve(tracks.size());
  for (const Track& t : tracks) {
    FeatureObservation o;
    o.id = t.id;
    o.age = t.age;
    o.uv0_px = toEigen(t.uv0);
    o.xy0_norm = t.xy0;
    o.has_cam1 = t.has_cam1;
    if (t.has_cam1) {
      o.uv1_px = toEigen(t.uv1);
      o.xy1_norm = t.xy1;
    }
    out.features.push_back(o);
    stats_.features_out_stereo += t.has_cam1;
  }
  stats_.features_out = int(out.features.size());

  tracks_.swap(tracks);
  std::swap(prev_pyr0_, pyr0_);
  prev_mean_grey_ = cur_mean_grey_;
  prev_noise_var0_ = noise_var0_;
  prev_t_ns_ = images.t_ns;
  has_prev_ = true;
  ++frame_index_;
  gyro_.discardBefore(images.t_ns);
  stats_.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace lmsckf::track

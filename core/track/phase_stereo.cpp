#include "track/phase_stereo.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/image_noise.h"
#include "common/statistics.h"
#include "track/grid_detector.h"
#include "track/stereo_geometry.h"
#include "track/temporal_ransac.h"

namespace lmsckf::track {

StereoPhase::StereoPhase(const StereoCalibration& calibration, const TrackerConfig& config)
    : model0_(calibration.cam0.model),
      model1_(calibration.cam1.model),
      config_(config),
      klt_(config),
      zncc_{config.zncc_noise_aware, config.zncc_noise_min_factor},
      R_C1_C0_(calibration.T_C1_C0().rotation()),
      t_C1_C0_(calibration.T_C1_C0().translation()),
      E_(essentialMatrix(R_C1_C0_, t_C1_C0_)),
      search_(model1_, R_C1_C0_, t_C1_C0_, config.stereo_search) {}

double StereoPhase::epipolarPx(const Eigen::Vector2d& xy0, const Eigen::Vector2d& xy1) const {
  return epipolarDistance(E_, xy0, xy1) * model1_.fu();
}

void StereoPhase::run(FrameContext& ctx, std::mt19937& rng) {
  std::vector<Track>& tracks = ctx.tracks;
  // Tracks (id != 0) carry last frame's cam1 observation, for the cam1 RANSAC.
  const size_t n = tracks.size();
  std::vector<uint8_t> prev_has_cam1(n);
  std::vector<Eigen::Vector2d> prev_xy1(n);
  for (size_t i = 0; i < n; ++i) {
    prev_has_cam1[i] = tracks[i].id != 0 && tracks[i].has_cam1;
    prev_xy1[i] = tracks[i].xy1;
    tracks[i].has_cam1 = false;
  }
  if (!ctx.has_cam1 || n == 0) return;

  std::vector<cv::Point2f> p0(n);
  for (size_t i = 0; i < n; ++i) p0[i] = tracks[i].uv0;
  std::vector<cv::Point2f> p1 = seeds(ctx);
  ctx.stats.stereo_attempted = int(n);
  std::vector<uint8_t> has_depth(n), searched(n, 0), searched_out(n, 0);
  for (size_t i = 0; i < n; ++i) has_depth[i] = tracks[i].depth_m > 0.0;
  if (config_.stereo_search.level > 0) searchCandidates(ctx, p0, p1, has_depth, searched, searched_out);
  // 1: KLT on refineLevels() (seeded within a pixel or two), 0: on the full pyramid, 2: none.
  std::vector<uint8_t> klt_mode(n);
  for (size_t i = 0; i < n; ++i) klt_mode[i] = searched_out[i] ? 2 : (has_depth[i] || searched[i]) ? 1 : 0;
  const std::vector<uchar> status = kltTwoPass(ctx, p0, p1, klt_mode);
  std::vector<size_t> fresh;  // candidates (id 0) whose stereo KLT converged
  for (size_t i = 0; i < n; ++i)
    if (tracks[i].id == 0 && status[i]) fresh.push_back(i);
  const std::vector<uint8_t> ambiguous = ambiguousCandidates(ctx, fresh, p0, p1);
  if (config_.zncc_noise_aware && config_.zncc_noise_from_stereo) measurePatchNoise(ctx, p0, p1, status, has_depth);
  acceptMatches(ctx, p0, p1, status, ambiguous, searched, searched_out);
  rejectTemporalCam1(ctx, prev_has_cam1, prev_xy1, rng);

  std::vector<double> epi;
  for (const Track& t : tracks)
    if (t.has_cam1) epi.push_back(epipolarPx(t.xy0, t.xy1));
  ctx.stats.stereo_matched = int(epi.size());
  ctx.stats.stereo_epipolar_px_median = upperMedian(epi).value_or(-1.0);

  for (const Track& t : tracks)
    if (t.id == 0 && !t.has_cam1) ctx.unmatched_new.push_back(t.uv0);
  if (config_.require_stereo_for_new) {
    tracks.erase(std::remove_if(tracks.begin(), tracks.end(), [](const Track& t) { return t.id == 0 && !t.has_cam1; }),
                 tracks.end());
  }
}

std::vector<cv::Point2f> StereoPhase::seeds(const FrameContext& ctx) const {
  // The previous depth when there is one (the point moved little in depth
  // since the last frame). Candidates take the median depth of the tracks in
  // their grid cell (the scene's depth varies smoothly): a seed far from the
  // true disparity lets KLT lock onto a look-alike along the epipolar line in
  // periodic texture.
  const std::vector<Track>& tracks = ctx.tracks;
  const size_t n = tracks.size();
  const GridLayout grid(model0_.width(), model0_.height(), config_.grid_rows, config_.grid_cols);
  std::vector<std::vector<double>> cell_depths(size_t(grid.cells()));
  std::vector<double> all_depths;
  for (size_t i = 0; i < n; ++i)
    if (tracks[i].depth_m > 0.0) {
      cell_depths[size_t(grid.cellOf(tracks[i].uv0))].push_back(tracks[i].depth_m);
      all_depths.push_back(tracks[i].depth_m);
    }
  std::vector<double> cell_seed(cell_depths.size(), config_.stereo_default_depth_m);
  const double global_seed =
      all_depths.size() >= 5 ? upperMedian(all_depths).value_or(-1.0) : config_.stereo_default_depth_m;
  for (size_t c = 0; c < cell_depths.size(); ++c)
    cell_seed[c] = cell_depths[c].size() >= 2 ? upperMedian(cell_depths[c]).value_or(-1.0) : global_seed;

  std::vector<cv::Point2f> p1(n);
  for (size_t i = 0; i < n; ++i) {
    const double d = tracks[i].depth_m > 0.0 ? tracks[i].depth_m : cell_seed[size_t(grid.cellOf(tracks[i].uv0))];
    // Depth 0: infinitely far (rotation only).
    Eigen::Vector3d p_C1 = R_C1_C0_ * tracks[i].xy0.homogeneous();
    if (d > 0.0) p_C1 = d * p_C1 + t_C1_C0_;
    const std::optional<Eigen::Vector2d> uv = model1_.project(p_C1);
    p1[i] = (uv && uv->allFinite()) ? toCv(*uv) : tracks[i].uv0;
  }
  return p1;
}

void StereoPhase::searchCandidates(FrameContext& ctx, const std::vector<cv::Point2f>& p0, std::vector<cv::Point2f>& p1,
                                   const std::vector<uint8_t>& has_depth, std::vector<uint8_t>& searched,
                                   std::vector<uint8_t>& searched_out) {
  const StereoSearchConfig& sc = config_.stereo_search;
  search_uv1_.assign(ctx.tracks.size(), cv::Point2f(-1.f, -1.f));
  const auto searchable = [&](size_t i) { return ctx.tracks[i].id == 0 && !has_depth[i]; };
  bool any = false;
  for (size_t i = 0; i < ctx.tracks.size() && !any; ++i) any = searchable(i);
  if (!any) return;  // no candidate: skip the level's noise estimate
  const cv::Mat& img0 = Klt::level(ctx.pyr0, sc.level);
  const cv::Mat& img1 = Klt::level(ctx.pyr1, sc.level);
  // The noise as the search level sees it: the enhancer's denoising blur
  // leaves low-pass noise that the level-0 estimate (a Laplacian) misses, and
  // the pyramid's smoothing and decimation make it nearly white on this level.
  double nv0 = 0.0, nv1 = 0.0;
  if (config_.zncc_noise_aware) {
    const double s0 = noiseSigmaGrey(img0, 2), s1 = noiseSigmaGrey(img1, 2);
    nv0 = s0 * s0;
    nv1 = s1 * s1;
  }
  for (size_t i = 0; i < ctx.tracks.size(); ++i) {
    if (!searchable(i)) continue;
    const EpipolarMatch m = search_.search(img0, img1, p0[i], ctx.tracks[i].xy0);
    ZnccResult z;
    z.zncc = m.zncc;
    z.var_a = m.var_a;
    z.var_b = m.var_b;
    const bool ok =
        m.found && (config_.zncc_noise_aware ? znccAccepts(z, sc.min_zncc, nv0, nv1, config_.zncc_noise_min_factor)
                                             : m.zncc >= sc.min_zncc);
    if (!ok) {
      searched_out[i] = 1;
      ++ctx.stats.rejected_stereo_search;
      continue;
    }
    p1[i] = m.uv1;
    search_uv1_[i] = m.uv1;
    searched[i] = 1;
  }
}

std::vector<uchar> StereoPhase::kltTwoPass(const FrameContext& ctx, const std::vector<cv::Point2f>& p0,
                                           std::vector<cv::Point2f>& p1, const std::vector<uint8_t>& klt_mode) const {
  const size_t n = p0.size();
  std::vector<uchar> status(n, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<size_t> idx;
    std::vector<cv::Point2f> a, b;
    for (size_t i = 0; i < n; ++i)
      if (klt_mode[i] == (pass == 0 ? 1 : 0)) {
        idx.push_back(i);
        a.push_back(p0[i]);
        b.push_back(p1[i]);
      }
    if (idx.empty()) continue;
    std::vector<uchar> st;
    klt_.track(ctx.pyr0, ctx.pyr1, a, b, st, pass == 0 ? klt_.refineLevels() : klt_.fullLevels());
    for (size_t k = 0; k < idx.size(); ++k) {
      status[idx[k]] = st[k];
      p1[idx[k]] = b[k];
    }
  }
  return status;
}

std::vector<uint8_t> StereoPhase::ambiguousCandidates(const FrameContext& ctx, const std::vector<size_t>& fresh,
                                                      const std::vector<cv::Point2f>& p0,
                                                      const std::vector<cv::Point2f>& p1) const {
  std::vector<uint8_t> ambiguous(p0.size(), 0);
  // A second KLT seeded at the near end (stereo_ambiguity_depth_m) must land
  // on the same spot; in periodic texture the two seeds converge to different
  // look-alikes along the epipolar line, which the epipolar test cannot see.
  if (config_.stereo_ambiguity_depth_m > 0.0) {
    std::vector<size_t> idx;
    std::vector<cv::Point2f> q0, q1;
    for (const size_t i : fresh) {
      const Eigen::Vector3d p_C1 =
          config_.stereo_ambiguity_depth_m * (R_C1_C0_ * ctx.tracks[i].xy0.homogeneous()) + t_C1_C0_;
      const std::optional<Eigen::Vector2d> uv = model1_.project(p_C1);
      if (!uv || !uv->allFinite()) continue;
      idx.push_back(i);
      q0.push_back(p0[i]);
      q1.push_back(toCv(*uv));
    }
    if (!idx.empty()) {
      std::vector<uchar> st;
      klt_.track(ctx.pyr0, ctx.pyr1, q0, q1, st, klt_.fullLevels());
      for (size_t k = 0; k < idx.size(); ++k) {
        const cv::Point2f d = q1[k] - p1[idx[k]];
        if (st[k] && std::hypot(d.x, d.y) > config_.forward_backward_px) ambiguous[idx[k]] = 1;
      }
    }
  }
  // Left-right check: the cam1 match tracked back into cam0 must return to
  // the corner. At an occlusion boundary the two views see different
  // backgrounds, and the way back lands elsewhere.
  if (config_.stereo_new_lr_check_px > 0.0 && !fresh.empty()) {
    std::vector<cv::Point2f> q1, q0;
    for (const size_t i : fresh) {
      q1.push_back(p1[i]);
      q0.push_back(p0[i]);
    }
    std::vector<uchar> st;
    klt_.track(ctx.pyr1, ctx.pyr0, q1, q0, st, klt_.refineLevels());
    for (size_t k = 0; k < fresh.size(); ++k) {
      const cv::Point2f d = q0[k] - p0[fresh[k]];
      if (!st[k] || std::hypot(d.x, d.y) > config_.stereo_new_lr_check_px) ambiguous[fresh[k]] = 1;
    }
  }
  return ambiguous;
}

void StereoPhase::measurePatchNoise(FrameContext& ctx, const std::vector<cv::Point2f>& p0,
                                    const std::vector<cv::Point2f>& p1, const std::vector<uchar>& status,
                                    const std::vector<uint8_t>& has_depth) {
  // Tracks seeded from their depth are true matches but for a few, so the
  // median is what noise (and resampling, and the two views' differences)
  // leaves a true match.
  const cv::Mat& img0 = ctx.pyr0[0];
  const cv::Mat& img1 = ctx.pyr1[0];
  const int zr = config_.patch_window_px / 2, zn = (2 * zr + 1) * (2 * zr + 1);
  patch_a_.resize(size_t(zn));
  patch_b_.resize(size_t(zn));
  std::vector<double> noise;
  for (size_t i = 0; i < ctx.tracks.size(); ++i) {
    if (!has_depth[i] || !status[i]) continue;
    const Eigen::Vector2d x1 = model1_.pixelToNormalized(toEigen(p1[i]));
    if (!(epipolarPx(ctx.tracks[i].xy0, x1) <= config_.stereo_epipolar_px)) continue;
    if (!samplePatch(img0, p0[i], zr, patch_a_.data()) || !samplePatch(img1, p1[i], zr, patch_b_.data())) continue;
    noise.push_back(noiseVarianceFromZncc(znccWithVariances(patch_a_.data(), patch_b_.data(), zn)));
  }
  // Fewer: keep the previous frame's value (the median of a handful is chance).
  constexpr size_t kMinMatches = 8;
  if (noise.size() >= kMinMatches) ctx.patch_noise_var = upperMedian(noise).value_or(0.0);
  ctx.stats.noise_sigma_patch = std::sqrt(ctx.patch_noise_var);
}

void StereoPhase::acceptMatches(FrameContext& ctx, const std::vector<cv::Point2f>& p0,
                                const std::vector<cv::Point2f>& p1, const std::vector<uchar>& status,
                                const std::vector<uint8_t>& ambiguous, const std::vector<uint8_t>& searched,
                                const std::vector<uint8_t>& searched_out) {
  TrackerStats& stats = ctx.stats;
  const cv::Mat& img0 = ctx.pyr0[0];
  const cv::Mat& img1 = ctx.pyr1[0];
  const int zr = config_.patch_window_px / 2, zn = (2 * zr + 1) * (2 * zr + 1);
  patch_a_.resize(size_t(zn));
  patch_b_.resize(size_t(zn));
  grad_a_.resize(size_t(zn));
  grad_b_.resize(size_t(zn));
  for (size_t i = 0; i < ctx.tracks.size(); ++i) {
    Track& t = ctx.tracks[i];
    if (searched_out[i]) continue;  // counted by the search
    if (!status[i] || !inImage(p1[i], img1, config_.track_border_px)) {
      ++stats.stereo_lost_klt;
      continue;
    }
    if (ambiguous[i]) {
      ++stats.rejected_ambiguous;
      continue;
    }
    // KLT refines the search's match; moving further than one search sample
    // (2^level px) means it left the ZNCC maximum for other structure.
    if (searched[i]) {
      const cv::Point2f d = p1[i] - search_uv1_[i];
      if (std::hypot(d.x, d.y) > float(1 << config_.stereo_search.level)) {
        ++stats.rejected_stereo_search;
        continue;
      }
    }
    const Eigen::Vector2d x1 = model1_.pixelToNormalized(toEigen(p1[i]));
    if (!(epipolarPx(t.xy0, x1) <= config_.stereo_epipolar_px)) {
      ++stats.rejected_epipolar;
      continue;
    }
    // Depth check: too close is an outlier; "behind" is accepted only within
    // one pixel of disparity noise of infinity (a far point), depth unknown.
    const std::optional<double> depth = triangulateDepth(R_C1_C0_, t_C1_C0_, t.xy0, x1);
    // Parallel rays (nullopt) are a point at infinity.
    const double disparity_px = depth ? model1_.fu() * t_C1_C0_.norm() / *depth : 0.0;
    const bool far = !depth || (*depth < 0.0 && disparity_px > -1.0);
    if (!far && *depth < config_.stereo_min_depth_m) {
      ++stats.rejected_depth;
      continue;
    }
    // Appearance: KLT minimises SSD from its seed and can settle on different
    // structure along the epipolar line (the epipolar test cannot see that);
    // the true match correlates at ~0.98, such false ones at ~0.5.
    if (config_.stereo_min_zncc > 0.0 && (!searched[i] || config_.stereo_search.level0_zncc) &&
        samplePatch(img0, p0[i], zr, patch_a_.data()) && samplePatch(img1, p1[i], zr, patch_b_.data()) &&
        !zncc_.accepts(
            patch_a_.data(), patch_b_.data(), zn,
            t.id == 0 ? std::max(config_.stereo_min_zncc, config_.stereo_new_min_zncc) : config_.stereo_min_zncc,
            patchNoiseVar(ctx.noise_var0, p0[i], ctx.patch_noise_var),
            patchNoiseVar(ctx.noise_var1, p1[i], ctx.patch_noise_var))) {
      ++stats.rejected_zncc_stereo;
      continue;
    }
    if (t.id == 0 && config_.stereo_new_min_gradient_zncc > 0.0 && !gradientAgrees(img0, img1, p0[i], p1[i], t.xy0)) {
      ++stats.rejected_gradient_stereo;
      continue;
    }
    t.has_cam1 = true;
    t.uv1 = p1[i];
    t.xy1 = x1;
    t.depth_m = far ? 0.0 : *depth;
  }
}

bool StereoPhase::gradientAgrees(const cv::Mat& img0, const cv::Mat& img1, const cv::Point2f& uv0,
                                 const cv::Point2f& uv1, const Eigen::Vector2d& xy0) {
  const int zr = config_.patch_window_px / 2;
  if (!samplePatch(img0, uv0, zr, patch_a_.data()) || !samplePatch(img1, uv1, zr, patch_b_.data())) return true;
  // The epipolar line of xy0 in cam1, l = E x0 (normalized coordinates): its
  // direction (l1, -l0), in pixels through the focal lengths.
  const Eigen::Vector3d l = E_ * xy0.homogeneous();
  Eigen::Vector2d d(l.y() * model1_.fu(), -l.x() * model1_.fv());
  if (!(d.norm() > 0.0)) return true;
  d.normalize();
  return directionalGradientZncc(patch_a_.data(), patch_b_.data(), zr, d.x(), d.y(), grad_a_.data(), grad_b_.data()) >=
         config_.stereo_new_min_gradient_zncc;
}

void StereoPhase::rejectTemporalCam1(FrameContext& ctx, const std::vector<uint8_t>& prev_has_cam1,
                                     const std::vector<Eigen::Vector2d>& prev_xy1, std::mt19937& rng) const {
  std::vector<size_t> both;
  for (size_t i = 0; i < ctx.tracks.size(); ++i)
    if (prev_has_cam1[i] && ctx.tracks[i].has_cam1) both.push_back(i);
  if (both.size() < 3) return;
  std::vector<Eigen::Vector2d> a(both.size()), b(both.size());
  for (size_t k = 0; k < both.size(); ++k) {
    a[k] = prev_xy1[both[k]];
    b[k] = ctx.tracks[both[k]].xy1;
  }
  const std::vector<uint8_t> inlier =
      temporalInliers(a, b, ctx.prior.R_C1cur_C1prev, ctx.prior.valid, model1_.fu(), config_.ransac, rng);
  for (size_t k = 0; k < both.size(); ++k) {
    if (inlier[k]) continue;
    Track& t = ctx.tracks[both[k]];
    t.has_cam1 = false;
    t.depth_m = 0.0;
    ++ctx.stats.rejected_ransac_cam1;
  }
}

}  // namespace lmsckf::track

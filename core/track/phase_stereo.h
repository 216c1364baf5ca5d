#pragma once
// Phase 3 of StereoTracker::track(): stereo matching cam0 -> cam1 of every
// track and candidate.
//  1. seeds: the previous depth, else the median depth of the tracks in the
//     candidate's grid cell (or of all tracks, or stereo_default_depth_m),
//     projected through the stereo extrinsics and cam1's model;
//  2. candidates only, with stereo_search.level > 0: an epipolar search
//     (epipolar_search.h) gives the seed, or rejects the candidate;
//     KLT in two passes: one pyramid level for tracks with a depth and
//     searched candidates (seeded within a pixel or two), the full pyramid for
//     the rest;
//  3. candidates only: an ambiguity re-match from a near seed
//     (stereo_ambiguity_depth_m) and a left-right check (stereo_new_lr_check_px);
//  4. per match: epipolar distance (E = [t]x R), depth, ZNCC of the two patches;
//     candidates also the ZNCC of their derivatives along the epipolar line;
//  5. two-point RANSAC on cam1 (temporal_ransac.h) for tracks matched in both
//     frames: a bad right observation loses only its cam1 part;
//  6. candidates without a match are reported (ctx.unmatched_new) and, with
//     require_stereo_for_new, removed.
#include <random>
#include <vector>

#include "dataset/calibration.h"
#include "track/epipolar_search.h"
#include "track/frame_context.h"
#include "track/klt.h"
#include "track/patch_ncc.h"
#include "track/tracker_config.h"

namespace lmsckf::track {

/// Copies the calibration and the config; its KLT and ZNCC gate are its own. Not thread-safe.
class StereoPhase {
 public:
  StereoPhase(const StereoCalibration& calibration, const TrackerConfig& config);

  /// Matches ctx.tracks in ctx.pyr1 (nothing without cam1 or tracks: every
  /// has_cam1 false). Reads ctx.prior (cam1 RANSAC), noise_var0/1; `rng`
  /// drives the RANSAC.
  void run(FrameContext& ctx, std::mt19937& rng);

  /// Distance of a match to cam0's epipolar line in cam1 (px).
  double epipolarPx(const Eigen::Vector2d& xy0, const Eigen::Vector2d& xy1) const;

 private:
  /// Step 1: cam1 seeds p1 for the cam0 pixels of ctx.tracks.
  std::vector<cv::Point2f> seeds(const FrameContext& ctx) const;
  /// Step 2, candidates without a depth: the epipolar search's match replaces
  /// the seed in p1 (searched[i] = 1) or rejects the candidate (searched_out[i] = 1).
  void searchCandidates(FrameContext& ctx, const std::vector<cv::Point2f>& p0, std::vector<cv::Point2f>& p1,
                        const std::vector<uint8_t>& has_depth, std::vector<uint8_t>& searched,
                        std::vector<uint8_t>& searched_out);
  /// Step 2: KLT from p0 into cam1, p1 = seeds in, matches out; klt_mode[i]
  /// 1: on refineLevels() (seeded), 0: on the full pyramid, 2: not tracked (status 0).
  std::vector<uchar> kltTwoPass(const FrameContext& ctx, const std::vector<cv::Point2f>& p0,
                                std::vector<cv::Point2f>& p1, const std::vector<uint8_t>& klt_mode) const;
  /// Step 3: per track, 1 when a candidate in `fresh` fails the ambiguity or
  /// left-right test.
  std::vector<uint8_t> ambiguousCandidates(const FrameContext& ctx, const std::vector<size_t>& fresh,
                                           const std::vector<cv::Point2f>& p0,
                                           const std::vector<cv::Point2f>& p1) const;
  /// Step 4, zncc_noise_from_stereo: ctx.patch_noise_var from the matches of
  /// the tracks seeded from a depth (has_depth) that pass the epipolar test.
  void measurePatchNoise(FrameContext& ctx, const std::vector<cv::Point2f>& p0, const std::vector<cv::Point2f>& p1,
                         const std::vector<uchar>& status, const std::vector<uint8_t>& has_depth);
  /// Step 4: sets has_cam1 / uv1 / xy1 / depth_m of the matches that pass.
  /// searched[i]: the candidate's seed came from the epipolar search; searched_out[i]: the search rejected it.
  void acceptMatches(FrameContext& ctx, const std::vector<cv::Point2f>& p0, const std::vector<cv::Point2f>& p1,
                     const std::vector<uchar>& status, const std::vector<uint8_t>& ambiguous,
                     const std::vector<uint8_t>& searched, const std::vector<uint8_t>& searched_out);
  /// Step 4, candidates: the two patches' derivatives along cam0's epipolar
  /// line of xy0 correlate at least stereo_new_min_gradient_zncc (true when a
  /// patch does not fit in its image: the other tests judge it).
  bool gradientAgrees(const cv::Mat& img0, const cv::Mat& img1, const cv::Point2f& uv0, const cv::Point2f& uv1,
                      const Eigen::Vector2d& xy0);
  /// Step 5: prev_has_cam1 / prev_xy1 = last frame's cam1 observation per track.
  void rejectTemporalCam1(FrameContext& ctx, const std::vector<uint8_t>& prev_has_cam1,
                          const std::vector<Eigen::Vector2d>& prev_xy1, std::mt19937& rng) const;

  CameraModel model0_, model1_;
  TrackerConfig config_;
  Klt klt_;
  ZnccGate zncc_;
  Eigen::Matrix3d R_C1_C0_;
  Eigen::Vector3d t_C1_C0_;
  Eigen::Matrix3d E_;
  EpipolarSearch search_;
  std::vector<cv::Point2f> search_uv1_;  ///< per track: the search's match (level-0 px), before KLT
  std::vector<float> patch_a_, patch_b_, grad_a_, grad_b_;
};

}  // namespace lmsckf::track

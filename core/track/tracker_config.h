#pragma once
// Parameters of the stereo feature tracker (FAST + pyramidal KLT, gyro-aided,
// S-MSCKF's image_processor as the functional model). Defaults work on EuRoC
// (752x480, 20 Hz, 200 Hz IMU).
#include <cstdint>
#include <string>

#include "common/config.h"

namespace lmsckf::track {

/// Temporal outlier rejection of one camera (temporal_ransac.h): gyro-aided
/// two-point RANSAC, a fundamental-matrix RANSAC without the prior. YAML
/// sub-map `ransac:` of the tracker.
struct RansacConfig {
  double threshold_px = 2.0;  ///< distance to the epipolar line (px)
  int max_iterations = 100;
  double confidence = 0.995;
  /// Below this median rotation-compensated displacement (px) the camera is
  /// treated as not translating: outliers are then points that moved at all.
  double static_motion_px = 0.5;
  /// Seed of the draws of both RANSACs (one std::mt19937 per tracker): runs
  /// are repeatable; other seeds measure how much of a result is chance.
  uint32_t seed = 12345;

  /// Reads the keys of the sub-map (ranges checked, unknown keys rejected).
  static RansacConfig fromYaml(const ConfigNode& node);
};

/// Multi-frame consistency of stereo tracks (landmark_check.h): every stereo
/// track must stay consistent with one 3D point under a pose estimated from
/// all tracks; catches occlusion-boundary corners that pass every two-view
/// test. YAML sub-map `landmark_check:` of the tracker.
struct LandmarkCheckConfig {
  bool enabled = true;
  double gate_cam0_px = 1.0;  ///< larger cam0 reprojection error: the track ends
  /// larger cam1 reprojection error along the epipolar line (a disparity
  /// error): the cam1 observation is dropped
  double gate_cam1_px = 1.5;
  int min_count = 12;  ///< fewer landmarks in view: no test this frame

  /// Reads the keys of the sub-map (ranges checked, unknown keys rejected).
  static LandmarkCheckConfig fromYaml(const ConfigNode& node);
};

/// A new feature's first stereo match by a 1-D ZNCC search along its
/// epipolar curve on a coarse pyramid level (epipolar_search.h), then KLT from
/// there on levels 1 and 0. YAML sub-map `stereo_search:` of the tracker.
struct StereoSearchConfig {
  /// Pyramid level of the search (1 = half resolution); 0 = off (KLT from the
  /// depth seed through the whole pyramid).
  int level = 1;
  double min_depth_m = 0.3;  ///< the curve is searched from infinity to this depth
  int patch_radius_px = 4;   ///< ZNCC patch (2r+1)^2 at the search level
  /// The best sample's ZNCC must reach this, scaled by what the noise measured
  /// at the search level leaves a perfect match (patch_ncc.h, znccAccepts,
  /// floor zncc_noise_min_factor); 0 = off: the search only seeds KLT, and
  /// the level-0 stereo ZNCC test judges the match.
  double min_zncc = 0.0;
  /// Also apply the level-0 stereo ZNCC test (stereo_new_min_zncc) to the
  /// refined match; false: the search level's test stands for it (level 0's
  /// noise estimate misses the enhancer's low-pass noise).
  bool level0_zncc = true;

  /// Reads the keys of the sub-map (ranges checked, unknown keys rejected).
  static StereoSearchConfig fromYaml(const ConfigNode& node);
};

/// Every parameter of StereoTracker; fromYaml reads launch_cfg/params/tracker.yaml.
struct TrackerConfig {
  // --- Detection: FAST in a grid, only in cells that lack features ---------
  int grid_rows = 4;           ///< cells vertically
  int grid_cols = 5;           ///< cells horizontally
  int grid_min_per_cell = 6;   ///< detect in a cell when it holds fewer tracks
  int grid_max_per_cell = 10;  ///< budget: a cell never holds more (longest tracks kept)
  int max_features = 200;      ///< total cap on live tracks
  int fast_threshold = 10;     ///< FAST intensity threshold (grey levels)
  /// FAST threshold relative to the measured cam0 noise sigma (the
  /// common/image_noise.h estimate): round(fast_noise_factor x sigma), at least
  /// fast_threshold_min, at most fast_threshold. A dark raw frame (grey ~17,
  /// sigma ~1.2) then still finds its low-contrast corners; 0 = off (always
  /// fast_threshold).
  double fast_noise_factor = 0.0;
  int fast_threshold_min = 4;  ///< floor of the noise-relative threshold (grey levels)
  /// A cell still short of grid_min_per_cell corners after the search at the FAST threshold is searched once
  /// more at round(fast_retry_noise_factor x the measured cam0 noise sigma), clamped to [fast_threshold_min,
  /// FAST threshold - 1]: smooth, low-contrast surfaces in dim light have corners only below the threshold, and
  /// the noise sets how low a corner can still be real. 0 = off.
  double fast_retry_noise_factor = 0.0;
  double min_distance_px = 12.0;  ///< new corners keep this distance to any live track
  int detect_border_px = 10;      ///< no detection this close to the image border
  /// Candidates that found no stereo match block their spot for this many
  /// frames (0 = off): saves re-detecting and re-matching them every frame.
  /// 5 (was 3): with the stereo ZNCC test more candidates fail, and their
  /// full-pyramid stereo KLT is the tracker's largest cost on low-texture
  /// EuRoC V1_01 (about -0.5 ms/frame).
  int detect_block_frames = 5;

  // --- KLT (cv::calcOpticalFlowPyrLK on precomputed pyramids) -------------
  /// Square KLT window side (even is fine: OpenCV centres it between pixels).
  /// OpenCV's LK loops take 8 pixels of a row per SIMD step and the rest one
  /// by one, so 16 costs less than 15, but it cost ATE on the held-out twins
  /// (docs/tracker.md, Speed): 15 stays the default.
  int klt_window_px = 15;
  /// Side (odd) of the patches the appearance tests compare (ZNCC, birth
  /// alignment): independent of the KLT window so that the gates keep their
  /// statistics when the window shrinks for speed.
  int patch_window_px = 15;
  int pyramid_levels = 3;  ///< max pyramid level (0 = no pyramid)
  /// Max pyramid level of the temporal KLT (at most pyramid_levels), seeded by
  /// the gyro prediction: what is left is the translation's flow, a few pixels.
  /// A track it loses, or that fails the forward-backward check, is tracked
  /// again through the whole pyramid. docs/tracker.md, "Speed, fourth pass".
  int klt_temporal_levels = 1;
  int klt_max_iterations = 30;
  double klt_epsilon = 0.01;  ///< px, stop when the update is smaller
  /// The same on the coarse pyramid levels (px of that level): their result
  /// only seeds the next finer level, which refines it to klt_epsilon anyway.
  /// Default = klt_epsilon: a looser stop (0.1-0.2) is faster but changed results (docs/tracker.md, Speed).
  double klt_coarse_epsilon = 0.01;
  double klt_min_eig = 1e-4;           ///< OpenCV minEigThreshold: rejects flat patches
  bool forward_backward_check = true;  ///< track back cur->prev, reject if it does not return
  double forward_backward_px = 1.0;    ///< max |back-tracked - original| (px)
  int track_border_px = 3;             ///< tracks closer than this to the border are dropped
  /// Scale the previous image by the ratio of the frames' mean grey before
  /// temporal KLT when it differs from 1 by more than 2 %: KLT minimises a
  /// plain SSD, and in a light ramp (30 % darker per frame) it slides off by
  /// a pixel or jumps to a look-alike.
  bool klt_gain_compensation = true;
  // Appearance checks (ZNCC over the KLT window, gain-invariant; 0 = off).
  /// Patch at the tracked position vs the patch at the previous position.
  double temporal_min_zncc = 0.9;
  /// Patch at the tracked position vs the patch where the track was born:
  /// catches a track that slowly slid off its point (drift, or a corner whose
  /// background changes behind an occluding edge).
  double birth_min_zncc = 0.95;
  /// Every ZNCC threshold (temporal, birth, stereo) is scaled by the
  /// correlation that the image noise leaves a perfect match
  /// (sqrt((1 - s_a^2/var_a)(1 - s_b^2/var_b)), s^2 = noise variance estimated
  /// per image, var = patch variance): strict on bright frames, where
  /// look-alikes correlate at 0.9, without starving dark or enhanced frames,
  /// where true matches correlate at 0.8. false = the thresholds as given.
  bool zncc_noise_aware = true;
  /// Align each track's patch to the one at its birth (translation, gain
  /// and offset free; core/track/patch_align.h) and drop it when the two
  /// positions differ by more than birth_max_drift_px: frame-to-frame KLT
  /// drifts on smooth texture, and the ZNCC cannot see a 1-2 px slide.
  /// New corners whose patch variance is less than this share signal (the
  /// rest is the image noise, zncc_noise_aware's estimate) are not born: in
  /// an enhanced dark frame they match look-alikes in cam1. 0 = off.
  double new_min_signal_share = 0.8;
  bool birth_align = true;
  double birth_max_drift_px = 0.5;
  /// Move the track to the aligned position (removes the drift instead of
  /// only bounding it).
  bool birth_align_correct = false;
  /// Measure the noise of the ZNCC tests also from the stereo matches of
  /// established tracks (median of noiseVarianceFromZncc, patch_ncc.h, over
  /// those seeded from a known depth) and use it where it exceeds the image's
  /// white-noise estimate: enhanced dark frames carry the denoising blur's
  /// low-pass noise, which lowers every true match's ZNCC but not the
  /// Laplacian-based estimate. The stereo test uses this frame's value, the
  /// temporal and birth tests the previous frame's.
  bool zncc_noise_from_stereo = true;
  /// The noise lowers a threshold by at most this factor.
  double zncc_noise_min_factor = 0.8;

  // --- Stereo (left -> right), checked against the epipolar constraint ----
  double stereo_epipolar_px = 2.0;      ///< max distance to the epipolar line in cam1 (px)
  double stereo_default_depth_m = 0.0;  ///< seed depth for new features; 0 = infinitely far
  /// New features are matched a second time from a seed at this depth and
  /// dropped when the two matches disagree (periodic texture); 0 = off.
  double stereo_ambiguity_depth_m = 0.0;
  double stereo_min_depth_m = 0.1;  ///< a match implying a closer point is rejected
  /// cam0 patch vs cam1 patch at the match (0 = off): a KLT that converged
  /// on different structure along the epipolar line passes the epipolar test.
  double stereo_min_zncc = 0.92;
  /// The same for a new feature's first match (the depth every later match
  /// is seeded from): a corner on an occlusion boundary looks different from
  /// the two cameras (the background shifts by the disparity difference).
  double stereo_new_min_zncc = 0.92;
  /// A new feature's cam1 match tracked back into cam0 must return within
  /// this distance (px; 0 = off): left-right consistency.
  double stereo_new_lr_check_px = 0.0;
  /// A new feature's first match: ZNCC of the two patches' derivatives along
  /// the epipolar line (patch_ncc.h, directionalGradientZncc) at least this
  /// (0 = off). Noise that differs between the cameras lowers it whatever its
  /// structure; a patch whose position along the line only noise fixes fails it.
  double stereo_new_min_gradient_zncc = 0.0;
  bool require_stereo_for_new = true;  ///< new features must match in cam1 when cam1 is present
  /// YAML sub-map `stereo_search:`: new features' first match by an epipolar search.
  StereoSearchConfig stereo_search;

  // --- Landmark check: multi-frame consistency (landmark_check.h) ----------
  /// YAML sub-map `landmark_check:`.
  LandmarkCheckConfig landmark_check;

  // --- Temporal outlier rejection: gyro-aided two-point RANSAC -------------
  /// YAML sub-map `ransac:` (cam0 and cam1 alike).
  RansacConfig ransac;

  // --- Gyro prior -----------------------------------------------------------
  /// Longest allowed interval between IMU samples covering the frame interval;
  /// longer = IMU gap: tracking runs without the rotation prior.
  double imu_max_gap_s = 0.025;
  int imu_buffer_size = 2000;  ///< samples kept (10 s at 200 Hz)

  // --- Track lifetime --------------------------------------------------------
  int max_track_age = 0;  ///< frames; 0 = unlimited (the backend decides)

  /// Reads every key (absent = default), validates, rejects unknown keys;
  /// throws ConfigError naming the file and the key.
  static TrackerConfig fromYaml(const ConfigNode& node);
  /// Range and consistency checks (fromYaml calls it; call it after editing fields in code).
  void validate(const std::string& source = "TrackerConfig") const;
};

}  // namespace lmsckf::track

#pragma once
// Phase 1 of StereoTracker::track(): temporal tracking in cam0, previous ->
// current frame.
//  - rotationPrior(): the bias-compensated gyro integrated between the two
//    stamps, conjugated by the camera-IMU extrinsics into R_Ccur_Cprev;
//  - run(): each previous track predicted through the camera model
//    (undistort -> rotate -> distort), KLT from that seed on the finest
//    klt_temporal_levels + 1 levels (on the previous image rescaled to the
//    current gain in a light ramp), forward-backward check, what they lose
//    again through the whole pyramid, two-point RANSAC (temporal_ransac.h), then the appearance tests
//    against the previous patch and the birth patch (ZNCC, birth alignment).
#include <random>
#include <vector>

#include "dataset/calibration.h"
#include "track/frame_context.h"
#include "track/gyro_integrator.h"
#include "track/klt.h"
#include "track/patch_ncc.h"
#include "track/tracker_config.h"

namespace lmsckf::track {

/// Copies the calibration and the config; the previous frame comes in the FrameContext. Not thread-safe.
class TemporalPhase {
 public:
  TemporalPhase(const StereoCalibration& calibration, const TrackerConfig& config);

  /// The rotation prior between the stamps prev_t_ns and t_ns (invalid when
  /// the IMU does not cover the interval); sets stats.prior_used, imu_gap,
  /// prior_rotation_deg.
  RotationPrior rotationPrior(const GyroIntegrator& gyro, int64_t prev_t_ns, int64_t t_ns, TrackerStats& stats) const;

  /// Tracks prev.tracks into ctx (reads ctx.prior, pyr0, mean_grey0,
  /// noise_var0; replaces ctx.tracks by the survivors, age + 1). `rng` drives
  /// the RANSAC. prev must be valid.
  void run(const PreviousFrame& prev, FrameContext& ctx, std::mt19937& rng);

 private:
  /// KLT of the tracks `idx` from p_prev (in prev_pyr) into ctx.pyr0 from the
  /// seeds in p_cur (overwritten) on max_level + 1 levels, then the
  /// forward-backward check. Per entry of idx: 0 kept, 1 lost by KLT or left
  /// the image, 2 failed the check.
  std::vector<uint8_t> forwardBackward(const std::vector<cv::Mat>& prev_pyr, const FrameContext& ctx,
                                       const std::vector<cv::Point2f>& p_prev, std::vector<cv::Point2f>& p_cur,
                                       const std::vector<size_t>& idx, int max_level) const;

  /// Drops tracks whose patch no longer looks like the previous one or the
  /// one at birth (temporal_min_zncc, birth_min_zncc), or that drifted from
  /// their birth patch (birth_align). prev_index: the previous track of each.
  void checkAppearance(const std::vector<cv::Point2f>& p_prev, const cv::Mat& prev_img, double prev_noise_var,
                       const std::vector<size_t>& prev_index, FrameContext& ctx);

  CameraModel model0_;
  TrackerConfig config_;
  Klt klt_;
  ZnccGate zncc_;
  Eigen::Matrix3d R_C0_I_, R_C1_I_;
  std::vector<cv::Mat> gain_pyr0_;  ///< previous image rescaled to the current gain (scratch)
  std::vector<float> patch_a_, patch_b_;
};

}  // namespace lmsckf::track

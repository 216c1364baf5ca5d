#pragma once
// Stereo feature tracker: FAST + pyramidal KLT, gyro-aided, with stereo and
// temporal outlier rejection. The functional model is S-MSCKF's
// image_processor (Sun et al. 2018); the structure is a plain class fed plain
// structs (no I/O, no threads).
//
// Per stereo frame (track()):
//  1. pyramids of both images (cv::buildOpticalFlowPyramid, reused by every
//     KLT call of the frame and, for cam0, by the next frame);
//  2. gyro prior: the bias-compensated gyro integrated between the two frame
//     stamps gives R_I_prev_I_cur, conjugated by the camera-IMU extrinsics
//     into R_Ccur_Cprev; each previous feature is predicted by
//     undistort -> rotate -> distort through the camera model;
//  3. KLT previous -> current left image seeded by the prediction, then the
//     forward-backward check;
//  4. two-point RANSAC (cam0) with the gyro rotation (or a fundamental-matrix
//     RANSAC without the prior);
//  5. grid pruning (longest tracks kept), FAST in cells lacking features;
//  6. left -> right KLT seeded by the stereo extrinsics and the previous depth,
//     epipolar check E = [t]x R, depth check; two-point RANSAC on cam1;
//  7. landmark check (landmark_check.h): every stereo track must stay
//     consistent with one 3D point under a pose estimated from all of them.
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <vector>

#include "common/feature_frame.h"
#include "common/gyro_bias_estimate.h"
#include "common/types.h"
#include "dataset/calibration.h"
#include "track/gyro_integrator.h"
#include "track/landmark_check.h"
#include "track/patch_align.h"
#include "track/tracker_config.h"
#include "track/tracker_stats.h"

namespace lmsckf::track {

class StereoTracker {
 public:
  /// Throws ConfigError for an invalid config, InputError("calibration", ...)
  /// for an unusable calibration (zero image size or focal length).
  StereoTracker(const StereoCalibration& calibration, const TrackerConfig& config);

  /// IMU samples in time order (raw gyro, or already bias-compensated).
  void addImu(const ImuSample& sample);
  /// Gyro bias subtracted from every later integration (only when valid).
  void setGyroBias(const GyroBiasEstimate& bias);

  /// Tracks one stereo frame. cam1 may be empty (mono continuation: tracks
  /// keep going in cam0 with has_cam1 = false). Throws InputError for images
  /// of the wrong type/size or a stamp not after the previous frame's.
  FeatureFrame track(const StereoImages& images);

  const TrackerStats& lastStats() const { return stats_; }
  const TrackerConfig& config() const { return config_; }
  const StereoCalibration& calibration() const { return calib_; }

  /// Forgets every track (the next frame starts afresh, ids keep increasing).
  void reset();

 private:
  struct BirthPatch {
    std::vector<float> values;
    double noise_var = 0.0;  ///< noise variance of the sampled values (grey levels^2)
    bool has_align = false;  ///< `align` usable (textured, not an edge)
    AlignTemplate align;     ///< for birth_align
  };
  struct Track {
    uint64_t id = 0;
    uint32_t age = 0;
    cv::Point2f uv0;
    Eigen::Vector2d xy0 = Eigen::Vector2d::Zero();
    bool has_cam1 = false;
    cv::Point2f uv1;
    Eigen::Vector2d xy1 = Eigen::Vector2d::Zero();
    double depth_m = 0.0;  ///< cam0 depth from the last stereo match, 0 = unknown
    /// cam0 patch (KLT window) where the track was born, for birth_min_zncc.
    std::shared_ptr<const BirthPatch> birth_patch;
  };

  void checkImage(const cv::Mat& img, const CameraModel& model, const char* which, int64_t t_ns) const;
  void buildPyramid(const cv::Mat& img, std::vector<cv::Mat>& pyr, bool with_derivatives) const;
  void trackTemporal(const std::vector<Track>& prev, int64_t t_ns, std::vector<Track>& cur);
  /// Drops tracks whose patch no longer looks like the previous one or the
  /// one at birth (temporal_min_zncc, birth_min_zncc).
  void checkTemporalAppearance(const std::vector<cv::Point2f>& p_prev, const cv::Mat& prev_img, std::vector<Track>& cur,
                               const std::vector<size_t>& prev_index);
  /// Mean grey on a sparse grid (the gain estimate of klt_gain_compensation).
  static double meanGrey(const cv::Mat& img);
  void pruneAndExpire(std::vector<Track>& tracks);
  void addNewFeatures(const cv::Mat& cam0, std::vector<Track>& tracks);
  void matchStereo(std::vector<Track>& tracks, const std::vector<Track>& prev, bool has_cam1);
  /// ZNCC test of patch_a_ against patch_b_ (n values) with the noise-aware
  /// threshold when zncc_noise_aware (noise variances of the two patches).
  bool patchesMatch(const float* a, const float* b, int n, double threshold, double noise_var_a,
                    double noise_var_b) const;
  /// Step 7: ends tracks inconsistent with their landmark in cam0, drops
  /// inconsistent cam1 observations.
  void checkLandmarks(std::vector<Track>& tracks);
  void rejectWithFundamental(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b,
                             std::vector<uint8_t>& inlier) const;

  StereoCalibration calib_;
  TrackerConfig config_;
  GyroIntegrator gyro_;
  cv::Size win_;
  cv::TermCriteria term_;

  Eigen::Matrix3d R_C0_I_, R_C1_I_, R_C1_C0_;
  Eigen::Vector3d t_C1_C0_;
  Eigen::Matrix3d E_;

  // Per-frame state (previous frame).
  bool has_prev_ = false;
  int64_t prev_t_ns_ = 0;
  std::vector<cv::Mat> prev_pyr0_;
  double prev_mean_grey_ = 0.0;
  std::vector<cv::Mat> gain_pyr0_;  ///< previous image rescaled to the current gain (scratch)
  double cur_mean_grey_ = 0.0;
  // Image noise variances (grey levels^2; 0 when zncc_noise_aware is off):
  // current cam0 / cam1, previous cam0 (as used by the temporal checks, i.e.
  // after gain compensation).
  double noise_var0_ = 0.0, noise_var1_ = 0.0, prev_noise_var0_ = 0.0, prev_img_noise_var_ = 0.0;
  std::vector<Track> tracks_;
  uint64_t next_id_ = 1;
  uint64_t frame_index_ = 0;
  /// Spots of recent candidates without a stereo match, with the frame index.
  std::vector<std::pair<cv::Point2f, uint64_t>> blocked_;

  // Scratch reused across frames (no reallocation in steady state).
  std::vector<cv::Mat> pyr0_, pyr1_;
  std::vector<float> patch_a_, patch_b_;
  Eigen::Matrix3d R_C0cur_C0prev_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_C1cur_C1prev_ = Eigen::Matrix3d::Identity();
  bool prior_ = false;

  std::optional<LandmarkCheck> landmark_check_;  ///< when config.landmark_check
  std::vector<LandmarkObservation> landmark_obs_;

  TrackerStats stats_;
  std::mt19937 rng_{12345u};
};

}  // namespace lmsckf::track

#pragma once
// The stereo MSCKF backend: feed IMU samples, gyro-bias estimates and the
// tracker's feature frames in timestamp order; get odometry at camera rate
// (addFeatures) and an IMU-rate propagated pose (imuRatePose).
// Deterministic: no threads, no randomness. Bad input (NaN, time going
// backwards) is rejected and reported in status(); nothing throws at run time.
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "common/feature_frame.h"
#include "common/gyro_bias_estimate.h"
#include "common/imu_buffer.h"
#include "common/odometry.h"
#include "common/types.h"
#include "dataset/calibration.h"
#include "msckf/chi2.h"
#include "msckf/dynamic_initializer.h"
#include "msckf/feature.h"
#include "msckf/gyro_bias_updater.h"
#include "msckf/health.h"
#include "msckf/initialization.h"
#include "msckf/msckf_config.h"
#include "msckf/propagation.h"
#include "msckf/state.h"
#include "msckf/window.h"

namespace lmsckf::msckf {

/// What the estimator did so far (counters, last errors, timing); a copy, cheap to read every frame.
struct EstimatorStatus {
  bool initialized = false;
  std::string message;  ///< what the estimator is doing / waiting for
  uint64_t imu_samples = 0;
  uint64_t frames = 0;           ///< feature frames accepted
  uint64_t rejected_inputs = 0;  ///< IMU samples / frames / bias estimates rejected
  std::string last_error;        ///< why the last input was rejected
  int divergences = 0;           ///< divergence detections
  int resets = 0;                ///< online resets performed
  std::string last_divergence;   ///< reason of the last one
  int window_size = 0;           ///< clones in the window
  int map_features = 0;          ///< tracks held in the map
  UpdateStats last_update;       ///< counters of the last frame's updates
  uint64_t total_features_used = 0;
  uint64_t total_chi2_rejects = 0;
  uint64_t total_triangulation_failures = 0;  ///< tracks dropped by triangulation checks
  double last_frame_ms = 0.0;                 ///< backend time of the last frame (propagation + update)
  double mean_frame_ms = 0.0;
  double max_frame_ms = 0.0;
  int64_t init_t_ns = 0;      ///< stamp of the last (re-)initialization
  std::string init_mode;      ///< how the filter was last started: "static", "dynamic", "given", "online reset"
  std::string init_flags;     ///< what the last dynamic initialization flagged ("" = nothing), e.g. b_a fixed at 0
  int dynamic_inits = 0;      ///< dynamic (in-motion) initializations, first start and re-initializations
  int reinits_in_motion = 0;  ///< of those, re-initializations after a divergence / reset
  /// Camera-IMU time offset t_d (camera stamp + t_d = IMU time) the clones are taken at, s: the estimate when
  /// time_offset.enabled (after the last frame), else the configured time_offset.initial_s.
  double time_offset_s = 0.0;
  double time_offset_sigma_s = 0.0;  ///< its 1-sigma (0 when not estimated)
};

/// The backend. Holds its own copies of the calibration and the configuration; owns the filter state,
/// the feature tracks (in its VisualUpdater) and the IMU buffers. Not thread-safe: one caller feeds it in
/// timestamp order. Frames: world G (gravity aligned, z up, origin and yaw of the IMU at initialization),
/// IMU I, cam0 C0, body B (calibration's T_B_I); outputs are body poses in G (= W of OdometryEstimate).
class Estimator {
 public:
  Estimator(const StereoCalibration& calibration, const MsckfConfig& config);

  void addImu(const ImuSample& sample);
  void addGyroBias(const GyroBiasEstimate& estimate);
  /// Camera-rate output: the pose at the frame's IMU time frame.t_ns + t_d (status().time_offset_s; = frame.t_ns
  /// when the offset is 0) after the update, or nullopt while not initialized / when the frame was rejected.
  std::optional<OdometryEstimate> addFeatures(const FeatureFrame& frame);
  /// The latest state propagated with every IMU sample received since the
  /// last frame (for planners); nullopt while not initialized.
  std::optional<OdometryEstimate> imuRatePose() const;
  EstimatorStatus status() const { return status_; }

  /// Starts the filter at a given state (tests, ground-truth starts). The
  /// extrinsics of `imu` are replaced by the calibration's.
  void initializeAt(const ImuState& imu);
  /// Forces the online reset (tests of the health path). With dynamic_init.enabled and the platform moving,
  /// the filter re-initializes in motion from the last window of frames (yaw and position carried over from
  /// the last good state) instead of re-opening the covariance around the current state; not when the IMU
  /// since the last good state has a hole (a spacing > max_imu_extrapolation_s): that reset keeps the pose.
  void forceReset(const std::string& reason);

  const FilterState& filterState() const { return x_; }
  const MsckfConfig& config() const { return config_; }
  Eigen::Isometry3d T_C1_C0() const { return visual_.T_C1_C0(); }

 private:
  bool rejectInput(const std::string& what);
  bool propagateTo(int64_t t_ns);
  void tryInitialize(int64_t t_ns);
  void startFilter(const ImuState& imu, const Eigen::MatrixXd& P);
  void onlineReset(const std::string& reason);
  /// Starts the filter from the dynamic initializer when enabled, the still window is full, the alignment
  /// is accepted and its speed exceeds min_speed_mps. Leaves "dynamic init: <why not>" in status_.message.
  bool tryDynamicInitialize(const StillnessReport& still, const std::optional<GyroBiasEstimate>& bias,
                            double min_speed_mps = -1.0);
  /// Propagation to the frame, its clone, the visual update and the health check (the initialized path of
  /// addFeatures; also the replay of the window's frames after a dynamic start).
  std::optional<OdometryEstimate> processFrame(const FeatureFrame& frame);
  void rememberGoodState();
  void resetImuRateState();
  /// The IMU time of a frame stamped t_ns: t_ns + the current t_d (estimate or configured value).
  int64_t imuTimeOf(int64_t t_ns) const;
  void reportTimeOffset();
  OdometryEstimate toOdometry(const ImuState& s, const ImuSample& last_imu) const;

  StereoCalibration calib_;
  MsckfConfig config_;
  ImuNoise noise_;
  Eigen::Vector3d g_G_;
  VisualUpdater visual_;                      ///< owns the feature tracks
  DynamicInitializer dynamic_;                ///< the last frames' stereo points (fed only when dynamic_init.enabled)
  std::deque<FeatureFrame> recent_frames_;    ///< the last window_s + 0.5 s of frames (dynamic_init.replay_window)
  std::optional<WorldAnchor> last_good_;      ///< pose after the last healthy frame
  std::optional<WorldAnchor> reinit_anchor_;  ///< where a pending re-initialization continues the world frame
  bool moving_by_vision_ = false;             ///< the last alignment was refused for constant velocity at speed
  GyroBiasUpdater gyro_bias_;
  HealthMonitor health_;
  ImuState extrinsics_;  ///< calibration's q_C0_I, p_I_C0
  Eigen::Isometry3d T_B_I_ = Eigen::Isometry3d::Identity();

  FilterState x_;
  bool initialized_ = false;
  ImuBuffer pending_imu_;  ///< samples newer than the filter time
  ImuBuffer history_imu_;  ///< the last stillness.window_s (still detector, resets)
  ImuSample prev_imu_;     ///< measurement at the filter time
  ImuState rate_state_;    ///< IMU-rate propagated copy
  ImuSample rate_prev_;
  int64_t last_imu_t_ns_ = 0;
  int64_t last_frame_t_ns_ = 0;
  bool have_imu_ = false, have_frame_ = false;
  std::optional<GyroBiasEstimate> bias_;  ///< latest valid corrector estimate
  double total_ms_ = 0.0;
  EstimatorStatus status_;
};

}  // namespace lmsckf::msckf

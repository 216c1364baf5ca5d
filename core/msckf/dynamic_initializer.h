#pragma once
// Dynamic initialization: the first state from a short window (~1 s) of stereo feature frames and IMU taken
// while moving. Stereo fixes the metric scale, so the visual-inertial alignment (Dong-Si & Mourikis 2012;
// OpenVINS ov_init "dynamic") has as unknowns only the velocity at the first frame v_0, gravity g_0 (both in
// the first frame's IMU frame I0), the accelerometer bias b_a and the gyro bias b_g; the feature positions
// are eliminated (variable projection):
//   y_kf = p_k + R_I0_Ik (R_I_C0 p_C0,kf + p_I_C0),   p_k = v_0 t_k + 1/2 g_0 t_k^2 + alpha_k(b_g, b_a),
//   p_f  = argmin sum_k |W_kf (y_kf - p_f)|^2,        residual e_kf = W_kf (y_kf - p_f),
// with p_C0,kf the stereo-triangulated point of track f in frame k, W_kf its whitening (lateral sigma
// sigma_n z, depth sigma sqrt(2) sigma_n z^2 / baseline), alpha_k and R_I0_Ik the IMU preintegration from the
// first frame. With b_g fixed (the corrector's estimate, else 0) the residual is linear in (v_0, g_0, b_a):
// one linear least-squares solve; then Gauss-Newton over (b_g, v_0, g_0 on the sphere |g_0| = g, b_a) refines,
// b_g being observed by the rotation consistency of the stereo points. Quality checks refuse a bad window.
#include <Eigen/Geometry>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "common/feature_frame.h"
#include "common/gyro_bias_estimate.h"
#include "common/imu_buffer.h"
#include "msckf/msckf_config.h"
#include "msckf/state.h"

namespace lmsckf::msckf {

/// A stereo-triangulated point of one frame, in cam0, with its whitening matrix (W^T W = inverse covariance).
struct StereoPoint {
  uint64_t id = 0;
  Eigen::Vector3d p_C0 = Eigen::Vector3d::Zero();  ///< m
  Eigen::Matrix3d W_C0 = Eigen::Matrix3d::Identity();
};

/// The stereo points of one feature frame.
struct InitFrame {
  int64_t t_ns = 0;
  std::vector<StereoPoint> points;
};

/// The alignment's answer: accepted or refused (with why), the solution and its quality.
struct DynamicInitResult {
  bool ok = false;
  std::string reason;  ///< why refused; flags when accepted ("" = none)
  bool acc_bias_estimated = false;
  bool constant_velocity = false;  ///< low acceleration excitation (flagged; refused if so configured)
  int frames = 0, features = 0, observations = 0, iterations = 0;
  double residual_rms = 0.0;  ///< whitened, per degree of freedom (1 = the noise model)
  double condition = 0.0;     ///< of the Jacobi-scaled information matrix
  double acc_excitation_mps2 = 0.0;
  double rotation_rad = 0.0;        ///< rotation over the window
  double speed_mps = 0.0;           ///< |v| at the newest frame (set once the alignment ran, refused or not)
  bool anchored = false;            ///< world frame continued from the anchor at one of the window's frames
  bool anchor_outside = false;      ///< an anchor was given but its frame is not in the window
  double gravity_error_mps2 = 0.0;  ///< | |g| of the linear solve| - g |
  /// The filter's initial state (stamp imu.t_ns: the window's first frame with replay_window and no anchor,
  /// else the newest) and its 21x21 covariance, propagated
  /// from the alignment's covariance (the solution's quality), plus the yaw and position sigmas of the world
  /// frame definition and the extrinsic sigmas.
  ImuState imu;
  Eigen::MatrixXd P;
  std::string summary() const;  ///< one line for the status
};

/// Where a re-initialization should put the world frame: the last good state (yaw and position carried over).
struct WorldAnchor {
  int64_t t_ns = 0;
  Eigen::Matrix3d R_G_I = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_G_I = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_pos = Eigen::Matrix3d::Zero();  ///< position covariance of that state (m^2)
  double yaw_sigma_rad = 0.0;
};

/// Keeps the stereo points of the last frames and solves the alignment on request. Owns its frame buffer;
/// the IMU comes from the caller's buffer.
class DynamicInitializer {
 public:
  /// Uses config.dynamic_init, gravity and the init_sigma_* of the world frame; sigma_norm: 1-sigma of a
  /// normalized coordinate; T_C1_C0, T_C0_I: the calibration's extrinsics.
  DynamicInitializer(const MsckfConfig& config, double sigma_norm, const Eigen::Isometry3d& T_C1_C0,
                     const Eigen::Isometry3d& T_C0_I);

  /// Triangulates the frame's stereo observations and keeps them (frames older than the window are dropped).
  void addFrame(const FeatureFrame& frame);
  void reset() { frames_.clear(); }
  const std::deque<InitFrame>& frames() const { return frames_; }

  /// Aligns the frames of the last window_s (ending at the newest frame) with the IMU of `imu`. `bias`: the
  /// gyro-bias corrector's estimate (start value and prior of b_g) or none. Without an anchor the world frame
  /// is that of static initialization (gravity aligned, yaw from gravityAlignedOrientation, origin at the IMU);
  /// with one, yaw and position continue the anchor's at the anchor's frame when it is in the window (else at
  /// the newest frame, flagged). `extrinsics`: q_C0_I, p_I_C0 copied into the state.
  DynamicInitResult solve(const ImuBuffer& imu, const std::optional<GyroBiasEstimate>& bias,
                          const std::optional<WorldAnchor>& anchor, const ImuState& extrinsics) const;

  /// The stereo point of one observation (cam0 ray and cam1 ray, closest depth along the cam0 ray);
  /// false when there is no cam1 match or the depth is outside (0.1 m, max_depth_m).
  bool triangulateStereo(const FeatureObservation& o, StereoPoint& out) const;

 private:
  MsckfConfig config_;
  double sigma_norm_;
  Eigen::Isometry3d T_C1_C0_, T_C0_I_;
  std::deque<InitFrame> frames_;
};

}  // namespace lmsckf::msckf

#pragma once
// Online gyro-bias estimator: the paper's complementary Kalman filter
// (Sec. 3.2, eqs. (8)-(14)) made observability-aware. Feed it every IMU
// sample in time order; read the bias estimate and compensate samples.
//
//   GyroBiasCorrector c(GyroBiasConfig::fromYaml(node), calib.imu);
//   for (each sample s) { c.addImu(s); publish(c.estimate(), c.compensate(s)); }
//
// Two sources of information on b_g:
//  * gravity update (gated): the accelerometer direction vs C(q_I_G) g tells
//    the tilt; a gyro bias makes the integrated tilt drift, so the filter
//    learns the bias components normal to gravity (in I). The component
//    along gravity is unobservable while the IMU keeps its orientation.
//  * zero-rate update: while the detector says "at rest", the gyro reading
//    itself is b_g + noise and measures all three components.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "bias/attitude_kinematics.h"
#include "bias/gyro_bias_config.h"
#include "bias/motion_window.h"
#include "common/gyro_bias_estimate.h"
#include "common/jpl_quaternion.h"
#include "common/types.h"
#include "dataset/calibration.h"

namespace lmsckf::bias {

/// What addImu() did with a sample.
enum class SampleResult {
  kInitialized,        ///< first usable sample: attitude from the accelerometer
  kAccepted,           ///< propagated (and maybe updated)
  kGap,                ///< dt > max_gap_s: not propagated, attitude re-initialized
  kDroppedOutOfOrder,  ///< t_ns <= last accepted t_ns
  kDroppedNonFinite,   ///< NaN/Inf in the sample
};
std::string toString(SampleResult r);

/// Per-axis (IMU frame) convergence.
enum class AxisStatus {
  kConverging,    ///< std above converged_sigma_radps, information arriving
  kConverged,     ///< std below converged_sigma_radps
  kUnobservable,  ///< mostly along gravity and not at rest: accelerometer blind to it
};
std::string toString(AxisStatus s);

struct GyroBiasCounters {
  uint64_t samples_in = 0;
  uint64_t accepted = 0;  ///< propagated samples (not counting init/gap restarts)
  uint64_t dropped_out_of_order = 0;
  uint64_t dropped_non_finite = 0;
  uint64_t gaps = 0;
  uint64_t gravity_updates = 0;
  uint64_t static_updates = 0;
  uint64_t gate_rejected_norm = 0;  ///< | |a_lp| - g | too large
  uint64_t gate_rejected_rate = 0;  ///< |w_lp - b| too large
  uint64_t gate_rejected_jerk = 0;  ///< |d a_lp/dt| too large
  /// Fraction of accepted samples that passed the gravity gate.
  double gateDutyCycle() const { return accepted ? double(gravity_updates) / double(accepted) : 0.0; }
  /// Fraction of accepted samples detected at rest.
  double staticDutyCycle() const { return accepted ? double(static_updates) / double(accepted) : 0.0; }
};

struct ObservabilityReport {
  Eigen::Vector3d gravity_dir_I = Eigen::Vector3d::UnitZ();  ///< unit gravity (up) direction in I
  Eigen::Vector3d sigma_radps = Eigen::Vector3d::Zero();     ///< per IMU axis
  double sigma_along_gravity_radps = 0.0;                    ///< std of the bias along gravity_dir_I
  double sigma_max_horizontal_radps = 0.0;                   ///< largest std normal to it
  std::array<AxisStatus, 3> axis{AxisStatus::kConverging, AxisStatus::kConverging, AxisStatus::kConverging};
};

class GyroBiasCorrector {
 public:
  explicit GyroBiasCorrector(const GyroBiasConfig& config = GyroBiasConfig{},
                             const ImuCalibration& imu = ImuCalibration{});

  /// Processes one sample. Never throws on bad samples: they are dropped,
  /// counted, and lastWarning() says why (the caller logs it).
  SampleResult addImu(const ImuSample& sample);

  const GyroBiasEstimate& estimate() const { return estimate_; }
  /// The sample with the current bias removed from its gyro reading.
  ImuSample compensate(const ImuSample& sample) const;

  const GyroBiasCounters& counters() const { return counters_; }
  ObservabilityReport observability() const;
  bool initialized() const { return initialized_; }
  /// Filter attitude q_I_G (world-to-IMU; yaw is arbitrary/unobserved).
  JplQuaternion attitude_I_G() const { return JplQuaternion(q_); }
  bool lastWasStatic() const { return last_static_; }
  bool lastWasGravityUpdate() const { return last_gravity_; }
  const std::string& lastWarning() const { return last_warning_; }
  const GyroBiasConfig& config() const { return cfg_; }
  /// Bias covariance (3x3), (rad/s)^2.
  Eigen::Matrix3d biasCovariance() const;

 private:
  void initialize(const ImuSample& s, const Eigen::Vector3d& acc_for_tilt);
  void restartAttitude(const Eigen::Vector3d& acc_for_tilt, double gap_s);
  void propagate(const Eigen::Vector3d& gyro_radps, double dt_s);
  void gravityUpdate(const Eigen::Vector3d& acc_mps2, double sigma_mps2);
  void staticUpdate(const Eigen::Vector3d& gyro_radps, const Eigen::Vector3d& sigma_radps);
  void afterStep();
  bool rateAgreesWithBias(const MotionStats& st) const;
  void refreshEstimate(int64_t t_ns);

  GyroBiasConfig cfg_;
  double sigma_g_density_;   ///< rad/s/sqrt(Hz), scaled
  double sigma_bw_density_;  ///< rad/s^2/sqrt(Hz), scaled
  double nominal_dt_s_;
  MotionWindow window_;

  bool initialized_ = false;
  int64_t last_t_ns_ = 0;
  Eigen::Vector3d last_gyro_radps_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d q_ = Eigen::Vector4d(0, 0, 0, 1);  ///< q_I_G, JPL [x y z w]
  Eigen::Vector3d b_ = Eigen::Vector3d::Zero();
  Matrix7d P7_ = Matrix7d::Zero();  ///< paper mode: [q (4), b (3)]
  Matrix6d P6_ = Matrix6d::Zero();  ///< error-state mode: [dtheta (3), db (3)]

  GyroBiasEstimate estimate_;
  GyroBiasCounters counters_;
  bool last_static_ = false;
  // Rest phase: the gravity direction when it began. A slow steady rotation
  // passes the window tests; its tilt keeps growing against this anchor.
  bool in_rest_ = false;
  bool rest_blocked_ = false;  ///< anchor violated: no rest until motion is seen
  Eigen::Vector3d rest_anchor_acc_ = Eigen::Vector3d::Zero();
  bool last_gravity_ = false;
  std::string last_warning_;
};

}  // namespace lmsckf::bias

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
//
// The filter arithmetic of the two forms (GyroBiasConfig::mode) lives in
// AttitudeBiasFilter's two implementations; this class owns the sample
// validation, the gap handling, the gates and the rest detector.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "bias/attitude_bias_filter.h"
#include "bias/gyro_bias_config.h"
#include "bias/motion_window.h"
#include "bias/rest_detector.h"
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
/// A short lower-case name for logs and status messages.
std::string toString(SampleResult r);

/// Per-axis (IMU frame) convergence.
enum class AxisStatus {
  kConverging,    ///< std above converged_sigma_radps, information arriving
  kConverged,     ///< std below converged_sigma_radps
  kUnobservable,  ///< mostly along gravity and not at rest: accelerometer blind to it
};
/// A short lower-case name for logs and status messages.
std::string toString(AxisStatus s);

/// Counters over the corrector's lifetime.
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

/// Which bias directions the data have constrained so far (IMU frame I, rad/s).
struct ObservabilityReport {
  Eigen::Vector3d gravity_dir_I = Eigen::Vector3d::UnitZ();  ///< unit gravity (up) direction in I
  Eigen::Vector3d sigma_radps = Eigen::Vector3d::Zero();     ///< per IMU axis
  double sigma_along_gravity_radps = 0.0;                    ///< std of the bias along gravity_dir_I
  double sigma_max_horizontal_radps = 0.0;                   ///< largest std normal to it
  std::array<AxisStatus, 3> axis{AxisStatus::kConverging, AxisStatus::kConverging, AxisStatus::kConverging};
};

/// The corrector. Owns its filter (AttitudeBiasFilter of config.mode), its window and rest detector;
/// copies the config and the IMU calibration's densities. Not thread-safe; samples in time order.
class GyroBiasCorrector {
 public:
  explicit GyroBiasCorrector(const GyroBiasConfig& config = GyroBiasConfig{},
                             const ImuCalibration& imu = ImuCalibration{});
  GyroBiasCorrector(const GyroBiasCorrector& o);
  GyroBiasCorrector& operator=(const GyroBiasCorrector& o);
  GyroBiasCorrector(GyroBiasCorrector&&) = default;
  GyroBiasCorrector& operator=(GyroBiasCorrector&&) = default;
  ~GyroBiasCorrector();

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
  JplQuaternion attitude_I_G() const { return JplQuaternion(filter_->attitude()); }
  bool lastWasStatic() const { return last_static_; }
  bool lastWasGravityUpdate() const { return last_gravity_; }
  const std::string& lastWarning() const { return last_warning_; }
  const GyroBiasConfig& config() const { return cfg_; }
  /// Bias covariance (3x3), (rad/s)^2.
  Eigen::Matrix3d biasCovariance() const { return filter_->biasCovariance(); }

 private:
  /// Drops a non-finite or out-of-order sample (counted, lastWarning set); false when dropped.
  bool validate(const ImuSample& s, SampleResult& dropped);
  void initialize(const ImuSample& s);
  /// dt > max_gap_s: no integration across the gap, attitude restarted from the accelerometer.
  void restartAfterGap(const ImuSample& s, double gap_s);
  /// One accepted sample: propagation, zero-rate detection and update, gated gravity update.
  void step(const ImuSample& s, double dt_s);
  void zeroRateStep(const ImuSample& s, const StillnessReport& rest);
  void gravityStep(const ImuSample& s, const MotionStats& st, const StillnessReport& rest);
  bool rateAgreesWithBias(const StillnessReport& rest) const;
  void finishSample(const ImuSample& s);

  GyroBiasConfig cfg_;
  double sigma_bw_density_;  ///< rad/s^2/sqrt(Hz), scaled
  double nominal_dt_s_;
  MotionWindow window_;
  RestDetector rest_;
  std::unique_ptr<AttitudeBiasFilter> filter_;  ///< the form of cfg_.mode; never null

  bool initialized_ = false;
  int64_t last_t_ns_ = 0;
  Eigen::Vector3d last_gyro_radps_ = Eigen::Vector3d::Zero();

  GyroBiasEstimate estimate_;
  GyroBiasCounters counters_;
  bool last_static_ = false;
  bool last_gravity_ = false;
  std::string last_warning_;
};

}  // namespace lmsckf::bias

#pragma once
// The one stillness (rest) detector of the core: is the platform at rest over a window of IMU samples? Used by the
// MSCKF's static initialization and resets (msckf/initialization) and by the gyro-bias corrector's zero-rate update
// (bias/rest_detector). Each user brings its own thresholds in a `stillness:` YAML sub-map with the same keys.
//
// The spreads are of block means (`block_s`), not of raw samples, when a block is set: rotor vibration of a MAV
// standing on the ground is ~1 m/s^2 sample to sample (real EuRoC V1_01) but averages out within 0.1 s, while real
// motion does not. A spread is the norm over the axes (sqrt of the trace of the covariance): the verdict does not
// depend on how the IMU is mounted.
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "common/config.h"
#include "common/imu_buffer.h"

namespace lmsckf {

/// Thresholds of the stillness test. A test whose threshold is 0 is not applied.
struct StillnessConfig {
  double window_s = 1.0;                ///< span looked at: (t_end - window_s, t_end]
  double block_s = 0.1;                 ///< spreads are of block means this long; 0 = of raw samples
  double max_acc_std_mps2 = 0.15;       ///< spread of the accelerometer (block means), norm over axes
  double max_gyro_std_radps = 0.03;     ///< spread of the gyro (block means), norm over axes
  double max_gyro_mean_radps = 0.2;     ///< |mean gyro| above this = rotating (0: off, e.g. when the bias is unknown)
  double max_gravity_error_mps2 = 0.5;  ///< | |mean acc| - g | (0: off)
  double max_tilt_change_rad = 0.0;     ///< angle between the mean accelerometer of the window's halves (0: off)

  /// Reads the keys of a `stillness:` sub-map over `defaults` (each user has its own), validated with errors that
  /// name the key.
  static StillnessConfig fromYaml(const ConfigNode& n, const StillnessConfig& defaults);
};

/// The detector's verdict on one window, with the statistics behind it (computed on the part of the window the
/// buffer holds, also when that is not enough for a verdict).
struct StillnessReport {
  bool enough_data = false;  ///< the buffer spans the whole window (95 %) with >= 3 blocks
  bool still = false;        ///< enough_data and every enabled test passed
  int samples = 0;           ///< raw samples in the window
  Eigen::Vector3d mean_acc_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gyro_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_axis_std_mps2 = Eigen::Vector3d::Zero();    ///< per-axis spread of the block means
  Eigen::Vector3d gyro_axis_std_radps = Eigen::Vector3d::Zero();  ///< per-axis spread of the block means
  double acc_std_mps2 = 0.0;                                      ///< norm of acc_axis_std_mps2
  double gyro_std_radps = 0.0;                                    ///< norm of gyro_axis_std_radps
  double tilt_change_rad = 0.0;  ///< angle between the mean accelerometer of the first and the second half
  std::string reason;            ///< why not still (for status messages); empty when still
};

/// Judges the samples of `imu` in (t_end_ns - window_s, t_end_ns]; `gravity_mps2` for the gravity test.
StillnessReport detectStillness(const ImuBuffer& imu, int64_t t_end_ns, const StillnessConfig& config,
                                double gravity_mps2);

}  // namespace lmsckf

#pragma once
// IMU measurements from the continuous trajectory (Furgale et al. 2013 error
// model, as in Kalibr / EuRoC's imu0/sensor.yaml):
//   w_m = w_I + b_g + n_g,   a_m = R_I_W (a_W - g_W) + b_a + n_a   (lever arm included)
//   n ~ N(0, sigma^2 * rate)          (white noise, continuous density sigma)
//   b_{k+1} = b_k + sigma_b * sqrt(dt) * N(0, 1)   (random walk, density sigma_b)
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/types.h"
#include "dataset/calibration.h"
#include "synth/spline_trajectory.h"

namespace lmsckf::synth {

/// g_W, m/s^2 (world z up).
inline const Eigen::Vector3d kGravityW(0.0, 0.0, -9.81);

/// Noise and bias model of the synthetic IMU (defaults: EuRoC's imu0/sensor.yaml densities).
struct ImuNoiseConfig {
  bool noise = true;                                                ///< add white noise
  bool biases = true;                                               ///< non-zero initial biases + random walk
  double gyro_noise_density = ImuCalibration{}.gyro_noise_density;  ///< rad/s/sqrt(Hz)
  double gyro_random_walk = ImuCalibration{}.gyro_random_walk;      ///< rad/s^2/sqrt(Hz)
  double acc_noise_density = ImuCalibration{}.acc_noise_density;    ///< m/s^2/sqrt(Hz)
  double acc_random_walk = ImuCalibration{}.acc_random_walk;        ///< m/s^3/sqrt(Hz)
  /// Initial bias magnitude per axis, drawn uniformly in [min, max] with a random sign.
  /// EuRoC's gyro biases are about 0.02-0.08 rad/s, accel 0.02-0.07 m/s^2.
  double gyro_bias_min_radps = 0.01, gyro_bias_max_radps = 0.08;
  double acc_bias_min_mps2 = 0.01, acc_bias_max_mps2 = 0.08;
};

/// One synthetic IMU sample with the true biases (for the ground truth).
struct SynthImuSample {
  ImuSample imu;                                              ///< what the sensor reports (in I)
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();  ///< true bias at this stamp
  Eigen::Vector3d acc_bias_mps2 = Eigen::Vector3d::Zero();    ///< true bias at this stamp
};

/// Noise-free angular rate and specific force of the IMU frame I (pose T_B_I
/// in the body) at trajectory time t_s.
ImuSample idealImu(const SplineTrajectory& traj, const Eigen::Isometry3d& T_B_I, double t_s);

/// Samples at the given stamps (ns, increasing; trajectory time = (t_ns - traj.t0Ns()) s). `rate_hz` scales the
/// white-noise densities to per-sample sigmas; deterministic per `seed`.
std::vector<SynthImuSample> synthesizeImu(const SplineTrajectory& traj, const Eigen::Isometry3d& T_B_I,
                                          const std::vector<int64_t>& stamps_ns, double rate_hz,
                                          const ImuNoiseConfig& cfg, uint64_t seed);

}  // namespace lmsckf::synth

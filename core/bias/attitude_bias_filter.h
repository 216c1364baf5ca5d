#pragma once
// The state of the gyro-bias corrector: attitude q_I_G and gyro bias b_g with their covariance, in one of two
// forms behind one interface (GyroBiasConfig::mode):
//  * PaperBiasFilter (paper_bias_filter.h): the paper's 7-state total-state EKF on [q (4 numbers), b_g], eqs. (8)-(14);
//  * ErrorStateBiasFilter (error_state_bias_filter.h): a multiplicative error-state EKF on [dtheta (3), db (3)].
// The corrector (gyro_bias_corrector.h) decides when to propagate and which measurement to apply; the filter only
// does the arithmetic. Both measurement updates go through the one EKF update (common/ekf_update.h).
#include <Eigen/Core>
#include <memory>

#include "bias/gyro_bias_config.h"

namespace lmsckf::bias {

/// Interface of the two filter forms. Owns its state (q_I_G, b_g, covariance) and a copy of the config; a plain
/// value behind a pointer (clone() is a deep copy); not thread-safe.
class AttitudeBiasFilter {
 public:
  virtual ~AttitudeBiasFilter() = default;

  /// The filter of cfg.mode. Densities: gyro white noise (rad/s/sqrt(Hz)) and bias random walk (rad/s^2/sqrt(Hz)),
  /// already scaled by the config's factors.
  static std::unique_ptr<AttitudeBiasFilter> create(const GyroBiasConfig& cfg, double gyro_noise_density,
                                                    double bias_walk_density);
  /// A deep copy of the filter (state, covariance, config).
  virtual std::unique_ptr<AttitudeBiasFilter> clone() const = 0;

  /// Restarts the attitude at the tilt of the specific force acc_mps2 (zero yaw) with cfg.initial_tilt_sigma_rad;
  /// the bias keeps its value and gets the covariance bias_cov_radps2 (uncorrelated with the new attitude).
  virtual void restart(const Eigen::Vector3d& acc_mps2, const Eigen::Matrix3d& bias_cov_radps2) = 0;
  /// Integrates the bias-corrected rate gyro_radps - b over dt_s (> 0) and propagates the covariance.
  virtual void propagate(const Eigen::Vector3d& gyro_radps, double dt_s) = 0;
  /// Gravity measurement (eq. (10)): z_mps2 = C(q_I_G) (0, 0, g) + n, n ~ N(0, sigma_mps2^2 I).
  virtual void gravityUpdate(const Eigen::Vector3d& z_mps2, double sigma_mps2) = 0;
  /// Zero-rate measurement at rest: gyro_radps = b_g + n, n ~ N(0, diag(sigma_radps^2)).
  virtual void zeroRateUpdate(const Eigen::Vector3d& gyro_radps, const Eigen::Vector3d& sigma_radps) = 0;
  /// The form's post-step normalization (paper: q3 := 0 and renormalize; error state: yaw marginalized).
  virtual void afterStep() = 0;
  /// Bias covariance (3x3), (rad/s)^2.
  virtual Eigen::Matrix3d biasCovariance() const = 0;

  /// JPL [x y z w] of q_I_G (world-to-IMU; yaw arbitrary).
  const Eigen::Vector4d& attitude() const { return q_; }
  /// b_g, rad/s, in I.
  const Eigen::Vector3d& bias() const { return b_; }
  /// Replaces b_g (rad/s, in I); the covariance is left as it is.
  void setBias(const Eigen::Vector3d& b_radps) { b_ = b_radps; }

 protected:
  AttitudeBiasFilter(const GyroBiasConfig& cfg, double gyro_noise_density, double bias_walk_density)
      : cfg_(cfg), qg_(gyro_noise_density * gyro_noise_density), qb_(bias_walk_density * bias_walk_density) {}

  GyroBiasConfig cfg_;                               ///< a copy
  double qg_;                                        ///< gyro white-noise density squared, (rad/s)^2/Hz
  double qb_;                                        ///< bias random-walk density squared, (rad/s^2)^2/Hz
  Eigen::Vector4d q_ = Eigen::Vector4d(0, 0, 0, 1);  ///< JPL [x y z w] of q_I_G
  Eigen::Vector3d b_ = Eigen::Vector3d::Zero();      ///< b_g, rad/s
};

}  // namespace lmsckf::bias

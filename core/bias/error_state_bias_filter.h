#pragma once
// The default form of the gyro-bias filter: a multiplicative error-state EKF on [dtheta (3, in I), db (3)],
// q_I_G = dq(dtheta) (x) q_hat (JPL). The update never touches yaw; with cfg.marginalize_yaw the yaw direction is
// removed from the covariance after each step (exact: world yaw is never measured and does not feed back into tilt).
#include "bias/attitude_bias_filter.h"
#include "bias/attitude_kinematics.h"

namespace lmsckf::bias {

/// The error-state form; see AttitudeBiasFilter for the meaning, units and frames of each call.
class ErrorStateBiasFilter : public AttitudeBiasFilter {
 public:
  ErrorStateBiasFilter(const GyroBiasConfig& cfg, double gyro_noise_density, double bias_walk_density)
      : AttitudeBiasFilter(cfg, gyro_noise_density, bias_walk_density) {}
  std::unique_ptr<AttitudeBiasFilter> clone() const override { return std::make_unique<ErrorStateBiasFilter>(*this); }

  void restart(const Eigen::Vector3d& acc_mps2, const Eigen::Matrix3d& bias_cov_radps2) override;
  void propagate(const Eigen::Vector3d& gyro_radps, double dt_s) override;
  void gravityUpdate(const Eigen::Vector3d& z_mps2, double sigma_mps2) override;
  void zeroRateUpdate(const Eigen::Vector3d& gyro_radps, const Eigen::Vector3d& sigma_radps) override;
  void afterStep() override;
  Eigen::Matrix3d biasCovariance() const override { return P_.bottomRightCorner<3, 3>(); }

 private:
  /// Update of the error-state columns `first`.. of H, then q <- dq(dtheta) (x) q, b += db.
  void update(int first, const Eigen::MatrixXd& H, const Eigen::Vector3d& residual, const Eigen::Matrix3d& R);

  Matrix6d P_ = Matrix6d::Zero();  ///< covariance of [dtheta (3), db (3)]
};

}  // namespace lmsckf::bias

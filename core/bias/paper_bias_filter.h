#pragma once
// The paper's form of the gyro-bias filter (Sec. 3.2, eqs. (8)-(14)): a 7-state total-state EKF on
// x = [q_I_G (4 numbers, JPL x y z w), b_g (3)], additive update of the four quaternion numbers, then q3 := 0 and
// renormalize (the paper's text after eq. (14)), the covariance carried through the same map.
#include "bias/attitude_bias_filter.h"
#include "bias/attitude_kinematics.h"

namespace lmsckf::bias {

/// The paper's form; see AttitudeBiasFilter for the meaning, units and frames of each call.
class PaperBiasFilter : public AttitudeBiasFilter {
 public:
  PaperBiasFilter(const GyroBiasConfig& cfg, double gyro_noise_density, double bias_walk_density)
      : AttitudeBiasFilter(cfg, gyro_noise_density, bias_walk_density) {}
  std::unique_ptr<AttitudeBiasFilter> clone() const override { return std::make_unique<PaperBiasFilter>(*this); }

  void restart(const Eigen::Vector3d& acc_mps2, const Eigen::Matrix3d& bias_cov_radps2) override;
  void propagate(const Eigen::Vector3d& gyro_radps, double dt_s) override;
  void gravityUpdate(const Eigen::Vector3d& z_mps2, double sigma_mps2) override;
  void zeroRateUpdate(const Eigen::Vector3d& gyro_radps, const Eigen::Vector3d& sigma_radps) override;
  void afterStep() override;
  Eigen::Matrix3d biasCovariance() const override { return P_.bottomRightCorner<3, 3>(); }

 private:
  /// x += dx on [q (4), b (3)] after the update of the columns `first`.. of H.
  void update(int first, const Eigen::MatrixXd& H, const Eigen::Vector3d& residual, const Eigen::Matrix3d& R);

  Matrix7d P_ = Matrix7d::Zero();  ///< covariance of [q (4), b (3)]
};

}  // namespace lmsckf::bias

#include "bias/error_state_bias_filter.h"

#include "common/ekf_update.h"
#include "common/jpl_quaternion.h"
#include "common/math.h"

namespace lmsckf::bias {

void ErrorStateBiasFilter::restart(const Eigen::Vector3d& acc_mps2, const Eigen::Matrix3d& bias_cov_radps2) {
  q_ = tiltFromAccelerometer(acc_mps2);
  const double st2 = cfg_.initial_tilt_sigma_rad * cfg_.initial_tilt_sigma_rad;
  P_.setZero();
  P_.topLeftCorner<3, 3>() = st2 * Eigen::Matrix3d::Identity();
  P_.bottomRightCorner<3, 3>() = bias_cov_radps2;
  afterStep();
}

void ErrorStateBiasFilter::propagate(const Eigen::Vector3d& gyro_radps, double dt_s) {
  const Eigen::Vector3d w_hat = gyro_radps - b_;
  const Matrix6d F = errorStateTransition(w_hat, dt_s);
  Matrix6d Q = Matrix6d::Zero();
  Q.topLeftCorner<3, 3>() = qg_ * dt_s * Eigen::Matrix3d::Identity();
  Q.bottomRightCorner<3, 3>() = qb_ * dt_s * Eigen::Matrix3d::Identity();
  q_ = integrateQuaternion(q_, w_hat, dt_s);
  q_.normalize();
  P_ = F * P_ * F.transpose() + Q;
  symmetrize(P_);
}

void ErrorStateBiasFilter::update(int first, const Eigen::MatrixXd& H, const Eigen::Vector3d& residual,
                                  const Eigen::Matrix3d& R) {
  Eigen::MatrixXd P = P_;
  const Eigen::VectorXd dx = ekfUpdate(P, {{first, static_cast<int>(H.cols())}}, H, residual, R);
  P_ = P;
  q_ = (JplQuaternion::fromSmallAngle(dx.head<3>()) * JplQuaternion(q_)).coeffs();
  b_ += dx.tail<3>();
}

void ErrorStateBiasFilter::gravityUpdate(const Eigen::Vector3d& z_mps2, double sigma_mps2) {
  // h(q) = (I - [dtheta]x) C(q_hat) g = h_hat + [h_hat]x dtheta: only the attitude columns.
  const Eigen::Vector3d h = predictedGravity(q_, cfg_.gravity_mps2);
  update(0, skew(h), z_mps2 - h, sigma_mps2 * sigma_mps2 * Eigen::Matrix3d::Identity());
}

void ErrorStateBiasFilter::zeroRateUpdate(const Eigen::Vector3d& gyro_radps, const Eigen::Vector3d& sigma_radps) {
  update(3, Eigen::MatrixXd::Identity(3, 3), gyro_radps - b_, sigma_radps.cwiseAbs2().asDiagonal());
}

void ErrorStateBiasFilter::afterStep() {
  if (!cfg_.marginalize_yaw) return;
  // World yaw error = the component of dtheta (in I) along gravity. It is
  // never measured and does not feed back into tilt (in the world frame
  // dtheta_dot = -C^T db has no attitude coupling), so dropping it from the
  // covariance is the exact marginal of [tilt, db]: M = diag(I - u u^T, I).
  const Eigen::Vector3d u = predictedGravity(q_, 1.0).normalized();
  Matrix6d M = Matrix6d::Identity();
  M.topLeftCorner<3, 3>() -= u * u.transpose();
  P_ = M * P_ * M.transpose();
  symmetrize(P_);
}

}  // namespace lmsckf::bias

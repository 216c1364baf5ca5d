#include "bias/paper_bias_filter.h"

#include "common/ekf_update.h"
#include "common/math.h"

namespace lmsckf::bias {

void PaperBiasFilter::restart(const Eigen::Vector3d& acc_mps2, const Eigen::Matrix3d& bias_cov_radps2) {
  q_ = tiltFromAccelerometer(acc_mps2);
  const double st2 = cfg_.initial_tilt_sigma_rad * cfg_.initial_tilt_sigma_rad;
  P_.setZero();
  // A small-angle tilt error dtheta moves the four numbers by 1/2 Xi(q) dtheta.
  const Matrix4x3d X = xiMatrix(q_);
  P_.topLeftCorner<4, 4>() = 0.25 * st2 * X * X.transpose();
  P_.bottomRightCorner<3, 3>() = bias_cov_radps2;
  afterStep();
}

void PaperBiasFilter::propagate(const Eigen::Vector3d& gyro_radps, double dt_s) {
  const Eigen::Vector3d w_hat = gyro_radps - b_;
  Vector7d x;
  x << q_, b_;
  const Matrix7d G = paperTransitionJacobian(x, gyro_radps, dt_s);  // eq. (12)
  // Gyro white noise enters like the rate: dq'/dn = dq'/dw (rate noise of
  // variance qg/dt over the step), the bias walks with qb*dt.
  const Matrix4x3d Jw = integrateQuaternionRateJacobian(q_, w_hat, dt_s);
  Matrix7d Q = Matrix7d::Zero();
  Q.topLeftCorner<4, 4>() = (qg_ / dt_s) * Jw * Jw.transpose();
  Q.bottomRightCorner<3, 3>() = qb_ * dt_s * Eigen::Matrix3d::Identity();
  q_ = integrateQuaternion(q_, w_hat, dt_s);  // eq. (9), closed form
  P_ = G * P_ * G.transpose() + Q;
  symmetrize(P_);
}

void PaperBiasFilter::update(int first, const Eigen::MatrixXd& H, const Eigen::Vector3d& residual,
                             const Eigen::Matrix3d& R) {
  Eigen::MatrixXd P = P_;
  const Eigen::VectorXd dx = ekfUpdate(P, {{first, static_cast<int>(H.cols())}}, H, residual, R);  // eq. (14)
  P_ = P;
  q_ += dx.head<4>();
  b_ += dx.tail<3>();
}

void PaperBiasFilter::gravityUpdate(const Eigen::Vector3d& z_mps2, double sigma_mps2) {
  const Eigen::Vector3d h = predictedGravity(q_, cfg_.gravity_mps2);  // eq. (11)
  // H of eq. (12): the bias columns are zero.
  const Eigen::MatrixXd H = paperMeasurementJacobian(q_, cfg_.gravity_mps2).leftCols<4>();
  update(0, H, z_mps2 - h, sigma_mps2 * sigma_mps2 * Eigen::Matrix3d::Identity());
}

void PaperBiasFilter::zeroRateUpdate(const Eigen::Vector3d& gyro_radps, const Eigen::Vector3d& sigma_radps) {
  update(4, Eigen::MatrixXd::Identity(3, 3), gyro_radps - b_, sigma_radps.cwiseAbs2().asDiagonal());
}

void PaperBiasFilter::afterStep() {
  // The paper: "q3 is set to zero after the state quantity is updated" so
  // the (unobservable) yaw does not wander; renormalize, and carry the
  // covariance through the same map so it stays consistent with the state.
  Eigen::Matrix4d J;
  if (cfg_.paper_zero_q3) {
    q_ = zeroQ3AndNormalize(q_, &J);
  } else {
    // Diagnostic: only renormalize (the additive update leaves the sphere).
    const double n = q_.norm();
    q_ /= n;
    J = (Eigen::Matrix4d::Identity() - q_ * q_.transpose()) / n;
  }
  Matrix7d Jx = Matrix7d::Identity();
  Jx.topLeftCorner<4, 4>() = J;
  P_ = Jx * P_ * Jx.transpose();
  symmetrize(P_);
}

}  // namespace lmsckf::bias

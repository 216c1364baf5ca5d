#include "msckf/initialization.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace lmsckf::msckf {

JplQuaternion gravityAlignedOrientation(const Eigen::Vector3d& mean_acc_I) {
  // Columns of R_I_G are the world axes in I: z_G is "up" = a / |a|.
  // G's x axis: the horizontal projection of the IMU axis most orthogonal to
  // gravity (well conditioned for any mounting; on EuRoC the IMU x axis is
  // vertical, so this picks y or z).
  const Eigen::Vector3d z = mean_acc_I.normalized();
  int axis = 0;
  z.cwiseAbs().minCoeff(&axis);
  Eigen::Vector3d x = Eigen::Vector3d::Unit(axis) - z(axis) * z;
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_I_G;
  R_I_G << x, y, z;
  return JplQuaternion::fromRotationMatrix(R_I_G);
}

Eigen::MatrixXd initialCovariance(const ImuState& imu, const MsckfConfig& c,
                                  const std::optional<GyroBiasEstimate>& bias, double velocity_sigma_mps) {
  auto sq = [](double v) { return v * v; };
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(kImuDim, kImuDim);
  // Roll/pitch vs yaw sigmas are given in G; the error dtheta is local (I):
  // P_theta = R_I_G diag(...) R_I_G^T.
  const Eigen::Matrix3d R_I_G = imu.R_I_G();
  const Eigen::Vector3d d(sq(c.init_sigma_roll_pitch_rad), sq(c.init_sigma_roll_pitch_rad), sq(c.init_sigma_yaw_rad));
  P.block<3, 3>(kTheta, kTheta) = R_I_G * d.asDiagonal() * R_I_G.transpose();
  if (bias && bias->valid)
    P.block<3, 3>(kBg, kBg) = c.gyro_bias_cov_scale * bias->covariance_radps2;
  else
    P.block<3, 3>(kBg, kBg).diagonal().setConstant(sq(c.init_sigma_gyro_bias_radps));
  P.block<3, 3>(kVel, kVel).diagonal().setConstant(sq(velocity_sigma_mps));
  P.block<3, 3>(kBa, kBa).diagonal().setConstant(sq(c.init_sigma_acc_bias_mps2));
  P.block<3, 3>(kPos, kPos).diagonal().setConstant(sq(c.init_sigma_position_m));
  if (c.estimate_extrinsics) {
    P.block<3, 3>(kThetaExt, kThetaExt).diagonal().setConstant(sq(c.extrinsic_rotation_sigma_rad));
    P.block<3, 3>(kPosExt, kPosExt).diagonal().setConstant(sq(c.extrinsic_translation_sigma_m));
  }
  return P;
}

void staticInitialState(const StillnessReport& still, int64_t t_ns, const MsckfConfig& config,
                        const ImuState& extrinsics, const std::optional<GyroBiasEstimate>& bias, ImuState& imu,
                        Eigen::MatrixXd& P) {
  imu = ImuState();
  imu.t_ns = t_ns;
  imu.q_C0_I = extrinsics.q_C0_I;
  imu.p_I_C0 = extrinsics.p_I_C0;
  imu.q_I_G = gravityAlignedOrientation(still.mean_acc_mps2);
  imu.b_g = (bias && bias->valid) ? bias->bias_radps : still.mean_gyro_radps;
  imu.q_I_G_null = imu.q_I_G;
  P = initialCovariance(imu, config, bias, config.init_sigma_velocity_mps);
}

}  // namespace lmsckf::msckf

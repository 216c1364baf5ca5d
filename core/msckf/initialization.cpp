#include "msckf/initialization.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace lmsckf::msckf {

StillnessReport detectStill(const ImuBuffer& imu, int64_t t_end_ns, const MsckfConfig& config) {
  StillnessReport rep;
  const int64_t window_ns = toNanoseconds(config.still_window_s);
  const int64_t t_begin = t_end_ns - window_ns;
  if (imu.empty() || imu.front().t_ns > t_begin + window_ns / 20) {
    rep.reason = "waiting for " + std::to_string(config.still_window_s) + " s of IMU data";
    return rep;
  }
  // The spread is measured on block means (still_block_s, 0.1 s by default),
  // not on raw samples: rotor vibration on a MAV standing on the ground is
  // ~1 m/s^2 sample to sample (real EuRoC V1_01) but averages out within a
  // block, while real motion does not. Block means at rest on V1_01: acc
  // 0.05-0.11 m/s^2, gyro 0.004-0.008 rad/s; after take-off gyro > 0.1.
  const int64_t block_ns = std::max<int64_t>(1, toNanoseconds(config.still_block_s));
  Eigen::Vector3d sa = Eigen::Vector3d::Zero(), sg = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> block_acc, block_gyro;
  Eigen::Vector3d ba = Eigen::Vector3d::Zero(), bg = Eigen::Vector3d::Zero();
  int n = 0, nb = 0;
  int64_t block = -1;
  auto closeBlock = [&] {
    if (nb == 0) return;
    block_acc.push_back(ba / nb);
    block_gyro.push_back(bg / nb);
    ba.setZero();
    bg.setZero();
    nb = 0;
  };
  for (const ImuSample& s : imu) {
    if (s.t_ns <= t_begin || s.t_ns > t_end_ns) continue;
    const int64_t b = (s.t_ns - t_begin - 1) / block_ns;
    if (b != block) closeBlock(), block = b;
    sa += s.acc_mps2;
    sg += s.gyro_radps;
    ba += s.acc_mps2;
    bg += s.gyro_radps;
    ++n;
    ++nb;
  }
  closeBlock();
  rep.samples = n;
  if (n < 10 || block_acc.size() < 3) {
    rep.reason = "too few IMU samples in the still window";
    return rep;
  }
  rep.enough_data = true;
  rep.mean_acc_mps2 = sa / n;
  rep.mean_gyro_radps = sg / n;
  auto spread = [](const std::vector<Eigen::Vector3d>& v) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const auto& x : v) m += x;
    m /= static_cast<double>(v.size());
    double ss = 0.0;
    for (const auto& x : v) ss += (x - m).squaredNorm();
    return std::sqrt(ss / static_cast<double>(v.size()));
  };
  rep.acc_std_mps2 = spread(block_acc);
  rep.gyro_std_radps = spread(block_gyro);
  std::ostringstream why;
  if (rep.acc_std_mps2 > config.still_max_acc_std_mps2)
    why << "moving: acc std " << rep.acc_std_mps2 << " > " << config.still_max_acc_std_mps2 << " m/s^2; ";
  if (rep.gyro_std_radps > config.still_max_gyro_std_radps)
    why << "moving: gyro std " << rep.gyro_std_radps << " > " << config.still_max_gyro_std_radps << " rad/s; ";
  if (rep.mean_gyro_radps.norm() > config.still_max_gyro_mean_radps)
    why << "rotating: mean gyro " << rep.mean_gyro_radps.norm() << " rad/s; ";
  if (std::fabs(rep.mean_acc_mps2.norm() - config.gravity_mps2) > config.still_max_gravity_error_mps2)
    why << "accelerating: |mean acc| " << rep.mean_acc_mps2.norm() << " m/s^2; ";
  rep.reason = why.str();
  rep.still = rep.reason.empty();
  return rep;
}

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

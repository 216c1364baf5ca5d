#include "msckf/augmentation.h"

#include "common/math.h"

namespace lmsckf::msckf {

CamState cloneFromImu(const ImuState& imu, int64_t t_ns) {
  CamState c;
  c.t_ns = t_ns;
  c.q_C0_G = imu.q_C0_I * imu.q_I_G;  // JPL: C(q_C0_I ⊗ q_I_G) = R_C0_I R_I_G
  c.p_G_C0 = imu.p_G_I + imu.R_I_G().transpose() * imu.p_I_C0;
  c.q_C0_G_null = c.q_C0_G;
  c.p_G_C0_null = c.p_G_C0;
  return c;
}

Eigen::Matrix<double, kCloneDim, kImuDim> cloneJacobian(const ImuState& imu) {
  // R_C0_G = (I - [dE]x) R_C0_I (I - [dth]x) R_I_G  =>  dtheta_C = R_C0_I dth + dE.
  // p_G_C0 = p + R_I_G^T (I + [dth]x) p_I_C0 + R_I_G^T dp_IC
  //        =>  dp_C = dp - R_I_G^T [p_I_C0]x dth + R_I_G^T dp_IC.
  Eigen::Matrix<double, kCloneDim, kImuDim> J = Eigen::Matrix<double, kCloneDim, kImuDim>::Zero();
  const Eigen::Matrix3d R_G_I = imu.R_I_G().transpose();
  J.block<3, 3>(0, kTheta) = imu.R_C0_I();
  J.block<3, 3>(0, kThetaExt) = Eigen::Matrix3d::Identity();
  J.block<3, 3>(3, kTheta) = -R_G_I * skew(imu.p_I_C0);
  J.block<3, 3>(3, kPos) = Eigen::Matrix3d::Identity();
  J.block<3, 3>(3, kPosExt) = R_G_I;
  return J;
}

Eigen::Matrix<double, kCloneDim, 1> cloneTimeOffsetJacobian(const ImuState& imu, const Eigen::Vector3d& w_I) {
  // The capture time is t + dt: JPL dR_I_G/dt = -[w_I]x R_I_G, so R_C0_G(t + dt) = (I - [R_C0_I w_I dt]x) R_C0_G
  // (dtheta_C = R_C0_I w_I dt), and d/dt (p + R_I_G^T p_I_C0) = v + R_I_G^T [w_I]x p_I_C0.
  Eigen::Matrix<double, kCloneDim, 1> J;
  J.head<3>() = imu.R_C0_I() * w_I;
  J.tail<3>() = imu.v_G_I + imu.R_I_G().transpose() * w_I.cross(imu.p_I_C0);
  return J;
}

void augmentState(FilterState& x, int64_t t_ns, const std::optional<CloneTiming>& timing) {
  const int n = x.dim();
  const Eigen::Matrix<double, kCloneDim, kImuDim> J = cloneJacobian(x.imu);
  CamState& c = x.clones[t_ns] = cloneFromImu(x.imu, t_ns);
  Eigen::Matrix<double, kCloneDim, 1> J_td = Eigen::Matrix<double, kCloneDim, 1>::Zero();
  if (timing) {
    J_td = cloneTimeOffsetJacobian(x.imu, timing->w_I);
    if (timing->dt_s != 0.0) {
      c.update(J_td * timing->dt_s);  // the pose dt_s later, to first order
      c.q_C0_G_null = c.q_C0_G;
      c.p_G_C0_null = c.p_G_C0;
    }
  }
  // New rows: J P_I* (+ J_td P_td*), new corner J P_II J^T (Mourikis eq. 16), with the t_d column when estimated.
  Eigen::MatrixXd JP = J * x.P.topRows(kImuDim);  // 6 x n
  Eigen::Matrix<double, kCloneDim, kCloneDim> corner;
  if (timing && timing->time_offset_index >= 0) {
    JP += J_td * x.P.row(timing->time_offset_index);
    corner = JP.leftCols<kImuDim>() * J.transpose() + JP.col(timing->time_offset_index) * J_td.transpose();
  } else {
    corner = JP.leftCols<kImuDim>() * J.transpose();
  }
  x.P.conservativeResize(n + kCloneDim, n + kCloneDim);
  x.P.block(n, 0, kCloneDim, n) = JP;
  x.P.block(0, n, n, kCloneDim) = JP.transpose();
  x.P.block<kCloneDim, kCloneDim>(n, n) = corner;
  symmetrize(x.P);
}

void removeClone(FilterState& x, int64_t t_ns) {
  const int idx = x.cloneIndex(t_ns);
  if (idx < 0) return;
  const int n = x.dim();
  const int tail = n - idx - kCloneDim;
  if (tail > 0) {
    x.P.block(idx, 0, tail, n) = x.P.block(idx + kCloneDim, 0, tail, n).eval();
    x.P.block(0, idx, n, tail) = x.P.block(0, idx + kCloneDim, n, tail).eval();
  }
  x.P.conservativeResize(n - kCloneDim, n - kCloneDim);
  x.clones.erase(t_ns);
}

}  // namespace lmsckf::msckf

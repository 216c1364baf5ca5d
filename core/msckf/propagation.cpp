#include "msckf/propagation.h"

#include "common/math.h"

namespace lmsckf::msckf {

ImuNoise imuNoiseFrom(const ImuCalibration& c, const MsckfConfig& k) {
  auto sq = [](double v) { return v * v; };
  ImuNoise n;
  n.gyro_var = sq(c.gyro_noise_density * k.gyro_noise_scale);
  n.gyro_bias_var = sq(c.gyro_random_walk * k.gyro_bias_noise_scale);
  n.acc_var = sq(c.acc_noise_density * k.acc_noise_scale);
  n.acc_bias_var = sq(c.acc_random_walk * k.acc_bias_noise_scale);
  return n;
}

namespace {

struct Deriv {
  Eigen::Vector4d dq;
  Eigen::Vector3d dv;
  Eigen::Vector3d dp;
};

// d/dt q_I_G = 1/2 Omega(w) q (Trawny eq. 108); d/dt v_G = R_I_G^T a + g; d/dt p = v.
Deriv dynamics(const Eigen::Vector4d& q, const Eigen::Vector3d& v, const Eigen::Vector3d& w_I,
               const Eigen::Vector3d& a_I, const Eigen::Vector3d& g_G) {
  Deriv d;
  d.dq = 0.5 * omegaMatrix(w_I) * q;
  d.dv = JplQuaternion(q).toRotationMatrix().transpose() * a_I + g_G;
  d.dp = v;
  return d;
}

}  // namespace

void integrateNominal(ImuState& s, const ImuSample& a, const ImuSample& b, const Eigen::Vector3d& g_G) {
  const double dt = static_cast<double>(b.t_ns - a.t_ns) * kNsToS;
  if (dt <= 0.0) return;
  const Eigen::Vector3d w0 = a.gyro_radps - s.b_g, w1 = b.gyro_radps - s.b_g;
  const Eigen::Vector3d a0 = a.acc_mps2 - s.b_a, a1 = b.acc_mps2 - s.b_a;
  const Eigen::Vector3d wm = 0.5 * (w0 + w1), am = 0.5 * (a0 + a1);
  const Eigen::Vector4d q = s.q_I_G.coeffs();
  const Eigen::Vector3d v = s.v_G_I, p = s.p_G_I;

  const Deriv k1 = dynamics(q, v, w0, a0, g_G);
  const Deriv k2 = dynamics(q + 0.5 * dt * k1.dq, v + 0.5 * dt * k1.dv, wm, am, g_G);
  const Deriv k3 = dynamics(q + 0.5 * dt * k2.dq, v + 0.5 * dt * k2.dv, wm, am, g_G);
  const Deriv k4 = dynamics(q + dt * k3.dq, v + dt * k3.dv, w1, a1, g_G);
  (void)p;
  s.q_I_G = JplQuaternion(q + dt / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq));
  s.v_G_I = v + dt / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
  s.p_G_I = s.p_G_I + dt / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
  s.t_ns = b.t_ns;
}

void errorStateDynamics(const ImuState& s, const Eigen::Vector3d& w_I, const Eigen::Vector3d& a_I, Matrix21d& F,
                        Matrix21x12d& G) {
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d R_G_I = s.R_I_G().transpose();
  F.setZero();
  G.setZero();
  // R_I_G = (I - [dtheta]x) R_hat: d(dtheta)/dt = -[w]x dtheta - db_g - n_g.
  F.block<3, 3>(kTheta, kTheta) = -skew(w_I);
  F.block<3, 3>(kTheta, kBg) = -I3;
  // d(dv)/dt = -R_G_I [a]x dtheta - R_G_I db_a - R_G_I n_a.
  F.block<3, 3>(kVel, kTheta) = -R_G_I * skew(a_I);
  F.block<3, 3>(kVel, kBa) = -R_G_I;
  F.block<3, 3>(kPos, kVel) = I3;
  G.block<3, 3>(kTheta, 0) = -I3;
  G.block<3, 3>(kBg, 3) = I3;
  G.block<3, 3>(kVel, 6) = -R_G_I;
  G.block<3, 3>(kBa, 9) = I3;
}

Matrix21d transitionMatrix(const Matrix21d& F, double dt_s) {
  const Matrix21d Fdt = F * dt_s;
  const Matrix21d Fdt2 = Fdt * Fdt;
  const Matrix21d Fdt3 = Fdt2 * Fdt;
  return Matrix21d::Identity() + Fdt + 0.5 * Fdt2 + (1.0 / 6.0) * Fdt3;
}

void constrainTransition(Matrix21d& Phi, const ImuState& before, const ImuState& after, double dt_s,
                         const Eigen::Vector3d& g_G) {
  // Hesch et al. 2014, eq. (39)-(42) in S-MSCKF's form: Phi_qq maps the old
  // first-estimate orientation onto the new one exactly, and the velocity and
  // position rows are corrected by the least change A' = A - (A u - w) s with
  // s = (u^T u)^-1 u^T so that Phi N_k = N_k+1 for the yaw direction.
  const Eigen::Matrix3d R_old = before.q_I_G_null.toRotationMatrix();
  Phi.block<3, 3>(kTheta, kTheta) = after.R_I_G() * R_old.transpose();
  const Eigen::Vector3d u = R_old * g_G;
  const Eigen::RowVector3d s = u.transpose() / u.squaredNorm();

  const Eigen::Matrix3d A1 = Phi.block<3, 3>(kVel, kTheta);
  const Eigen::Vector3d w1 = skew(before.v_G_I_null - after.v_G_I) * g_G;
  Phi.block<3, 3>(kVel, kTheta) = A1 - (A1 * u - w1) * s;

  const Eigen::Matrix3d A2 = Phi.block<3, 3>(kPos, kTheta);
  const Eigen::Vector3d w2 = skew(dt_s * before.v_G_I_null + before.p_G_I_null - after.p_G_I) * g_G;
  Phi.block<3, 3>(kPos, kTheta) = A2 - (A2 * u - w2) * s;
}

Matrix21d propagateImuBlock(FilterState& x, const ImuSample& a, const ImuSample& b, const ImuNoise& noise,
                            const Eigen::Vector3d& g_G, bool observability_constraint) {
  const double dt = static_cast<double>(b.t_ns - a.t_ns) * kNsToS;
  if (dt <= 0.0) return Matrix21d::Identity();
  Matrix21d F;
  Matrix21x12d G;
  errorStateDynamics(x.imu, a.gyro_radps - x.imu.b_g, a.acc_mps2 - x.imu.b_a, F, G);
  Matrix21d Phi = transitionMatrix(F, dt);

  const ImuState before = x.imu;
  integrateNominal(x.imu, a, b, g_G);
  if (observability_constraint) constrainTransition(Phi, before, x.imu, dt, g_G);
  x.imu.q_I_G_null = x.imu.q_I_G;
  x.imu.v_G_I_null = x.imu.v_G_I;
  x.imu.p_G_I_null = x.imu.p_G_I;

  Eigen::Matrix<double, 12, 12> Qc = Eigen::Matrix<double, 12, 12>::Zero();
  Qc.block<3, 3>(0, 0).diagonal().setConstant(noise.gyro_var);
  Qc.block<3, 3>(3, 3).diagonal().setConstant(noise.gyro_bias_var);
  Qc.block<3, 3>(6, 6).diagonal().setConstant(noise.acc_var);
  Qc.block<3, 3>(9, 9).diagonal().setConstant(noise.acc_bias_var);
  // Discrete noise, S-MSCKF: Q = Phi G Qc G^T Phi^T dt.
  const Matrix21x12d PhiG = Phi * G;
  const Matrix21d Q = PhiG * Qc * PhiG.transpose() * dt;
  const Matrix21d P_II = x.P.topLeftCorner<kImuDim, kImuDim>();
  Matrix21d P_new = Phi * P_II * Phi.transpose() + Q;
  x.P.topLeftCorner<kImuDim, kImuDim>() = 0.5 * (P_new + P_new.transpose());
  return Phi;
}

void applyToCrossCovariance(FilterState& x, const Matrix21d& Phi) {
  const int n = x.dim();
  if (n == kImuDim) return;
  const Eigen::MatrixXd P_IC = Phi * x.P.topRightCorner(kImuDim, n - kImuDim);
  x.P.topRightCorner(kImuDim, n - kImuDim) = P_IC;
  x.P.bottomLeftCorner(n - kImuDim, kImuDim) = P_IC.transpose();
}

Matrix21d propagate(FilterState& x, const ImuSample& a, const ImuSample& b, const ImuNoise& noise,
                    const Eigen::Vector3d& g_G, bool observability_constraint) {
  Matrix21d Phi = propagateImuBlock(x, a, b, noise, g_G, observability_constraint);
  applyToCrossCovariance(x, Phi);
  return Phi;
}

}  // namespace lmsckf::msckf

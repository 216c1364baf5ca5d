#include "bias/gyro_bias_corrector.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/math.h"

namespace lmsckf::bias {

std::string toString(SampleResult r) {
  switch (r) {
    case SampleResult::kInitialized:
      return "initialized";
    case SampleResult::kAccepted:
      return "accepted";
    case SampleResult::kGap:
      return "gap";
    case SampleResult::kDroppedOutOfOrder:
      return "dropped_out_of_order";
    case SampleResult::kDroppedNonFinite:
      return "dropped_non_finite";
  }
  return "?";
}

std::string toString(AxisStatus s) {
  switch (s) {
    case AxisStatus::kConverging:
      return "converging";
    case AxisStatus::kConverged:
      return "converged";
    case AxisStatus::kUnobservable:
      return "unobservable";
  }
  return "?";
}

namespace {
std::size_t samplesFor(double window_s, double rate_hz) {
  return static_cast<std::size_t>(std::max(1.0, std::round(window_s * rate_hz)));
}

// Joseph-form covariance update (eq. (14) with P = (I-KH)P(I-KH)^T + KRK^T,
// which stays symmetric positive semi-definite under round-off).
template <int N, int M>
void josephUpdate(Eigen::Matrix<double, N, N>& P, const Eigen::Matrix<double, M, N>& H,
                  const Eigen::Matrix<double, M, M>& R, const Eigen::Matrix<double, N, M>& K) {
  const Eigen::Matrix<double, N, N> IKH = Eigen::Matrix<double, N, N>::Identity() - K * H;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  symmetrize(P);
}
}  // namespace

GyroBiasCorrector::GyroBiasCorrector(const GyroBiasConfig& config, const ImuCalibration& imu)
    : cfg_(config),
      sigma_g_density_(imu.gyro_noise_density * config.gyro_noise_scale),
      sigma_bw_density_(imu.gyro_random_walk * config.bias_walk_scale),
      nominal_dt_s_(1.0 / (imu.rate_hz > 0 ? imu.rate_hz : 200.0)),
      window_(samplesFor(config.static_window_s, imu.rate_hz > 0 ? imu.rate_hz : 200.0),
              samplesFor(config.lowpass_window_s, imu.rate_hz > 0 ? imu.rate_hz : 200.0), nominal_dt_s_) {}

ImuSample GyroBiasCorrector::compensate(const ImuSample& s) const {
  ImuSample out = s;
  out.gyro_radps -= estimate_.bias_radps;
  return out;
}

Eigen::Matrix3d GyroBiasCorrector::biasCovariance() const {
  return cfg_.mode == FilterMode::kPaper ? Eigen::Matrix3d(P7_.bottomRightCorner<3, 3>())
                                         : Eigen::Matrix3d(P6_.bottomRightCorner<3, 3>());
}

SampleResult GyroBiasCorrector::addImu(const ImuSample& s) {
  ++counters_.samples_in;
  last_static_ = last_gravity_ = false;
  if (!s.gyro_radps.allFinite() || !s.acc_mps2.allFinite()) {
    ++counters_.dropped_non_finite;
    std::ostringstream os;
    os << "IMU sample t_ns=" << s.t_ns << " has a non-finite value: dropped";
    last_warning_ = os.str();
    return SampleResult::kDroppedNonFinite;
  }
  if (initialized_ && s.t_ns <= last_t_ns_) {
    ++counters_.dropped_out_of_order;
    std::ostringstream os;
    os << "IMU sample t_ns=" << s.t_ns << " is not after the last one (" << last_t_ns_ << "): dropped";
    last_warning_ = os.str();
    return SampleResult::kDroppedOutOfOrder;
  }
  if (!initialized_) {
    window_.push(s);
    initialize(s, s.acc_mps2);
    return SampleResult::kInitialized;
  }

  const double dt = toSeconds(s.t_ns - last_t_ns_);
  if (dt > cfg_.max_gap_s) {
    // The rate over the gap is unknown: do not integrate across it. Keep the
    // bias (inflated by its random walk), restart the attitude from gravity.
    ++counters_.gaps;
    std::ostringstream os;
    os << "IMU gap of " << dt << " s before t_ns=" << s.t_ns << " (max_gap_s " << cfg_.max_gap_s
       << "): attitude restarted from the accelerometer";
    last_warning_ = os.str();
    window_.clear();
    window_.push(s);
    in_rest_ = rest_blocked_ = false;
    restartAttitude(s.acc_mps2, dt);
    last_t_ns_ = s.t_ns;
    last_gyro_radps_ = s.gyro_radps;
    refreshEstimate(s.t_ns);
    return SampleResult::kGap;
  }

  ++counters_.accepted;
  // Rate held over [t_{k-1}, t_k]: the mean of both readings (midpoint).
  propagate(0.5 * (last_gyro_radps_ + s.gyro_radps), dt);
  window_.push(s);
  const MotionStats& st = window_.stats();

  // Zero-rate detector: the platform is at rest when the gyro and the
  // accelerometer scatter little and the gravity direction did not move
  // across the window (robust to rotor vibration, which is zero-mean).
  const bool window_still = st.full && (st.gyro_std_radps.array() < cfg_.static_gyro_std_max_radps).all() &&
                            (st.acc_std_mps2.array() < cfg_.static_acc_std_max_mps2).all();
  bool at_rest = cfg_.static_update && window_still && st.tilt_change_rad < cfg_.static_tilt_change_max_rad &&
                 rateAgreesWithBias(st);
  if (rest_blocked_) {
    // Re-arm only on clear motion (the window tests flicker near their limits).
    if (!window_still || st.tilt_change_rad >= 2.0 * cfg_.static_tilt_change_max_rad) rest_blocked_ = false;
    at_rest = false;
  } else if (!at_rest) {
    in_rest_ = false;
  } else if (!in_rest_) {
    in_rest_ = true;
    rest_anchor_acc_ = st.acc_mean_mps2;
  } else {
    const double drift =
        std::atan2(rest_anchor_acc_.cross(st.acc_mean_mps2).norm(), rest_anchor_acc_.dot(st.acc_mean_mps2));
    if (drift >= cfg_.static_tilt_change_max_rad) {
      in_rest_ = false;
      rest_blocked_ = true;
      at_rest = false;
    }
  }
  if (at_rest) {
    // Rest is detected (and counted) always; its information is capped.
    if (biasCovariance().diagonal().cwiseMax(0.0).cwiseSqrt().maxCoeff() >= cfg_.static_min_bias_sigma_radps)
      staticUpdate(s.gyro_radps, st.gyro_std_radps.cwiseMax(cfg_.static_sigma_min_radps));
    ++counters_.static_updates;
    last_static_ = true;
  }

  // Gravity gate on the short moving averages (per-sample values are
  // dominated by rotor vibration, ~1 m/s^2 std on EuRoC).
  const double norm_err = std::abs(st.acc_lp_mps2.norm() - cfg_.gravity_mps2);
  const double rate = (st.gyro_lp_radps - b_).norm();
  if (norm_err >= cfg_.gate_acc_norm_tol_mps2) {
    ++counters_.gate_rejected_norm;
  } else if (rate >= cfg_.gate_gyro_max_radps) {
    ++counters_.gate_rejected_rate;
  } else if (st.jerk_lp_mps3 >= cfg_.gate_jerk_max_mps3) {
    ++counters_.gate_rejected_jerk;
  } else {
    const double sigma = std::max(cfg_.acc_sigma_min_mps2, st.acc_std_mps2.mean());
    gravityUpdate(s.acc_mps2, sigma);
    ++counters_.gravity_updates;
    last_gravity_ = true;
  }
  afterStep();
  last_t_ns_ = s.t_ns;
  last_gyro_radps_ = s.gyro_radps;
  refreshEstimate(s.t_ns);
  return SampleResult::kAccepted;
}

bool GyroBiasCorrector::rateAgreesWithBias(const MotionStats& st) const {
  const Eigen::Vector3d var_b = biasCovariance().diagonal().cwiseMax(0.0);
  const double n = static_cast<double>(std::max<std::size_t>(1, window_.staticSize()));
  for (int i = 0; i < 3; ++i) {
    const double sd = std::sqrt(var_b(i) + st.gyro_std_radps(i) * st.gyro_std_radps(i) / n);
    if (std::abs(st.gyro_mean_radps(i) - b_(i)) >= cfg_.static_rate_nsigma * sd + cfg_.static_rate_tol_radps)
      return false;
  }
  return true;
}

void GyroBiasCorrector::initialize(const ImuSample& s, const Eigen::Vector3d& acc) {
  q_ = tiltFromAccelerometer(acc);
  b_.setZero();
  const double st2 = cfg_.initial_tilt_sigma_rad * cfg_.initial_tilt_sigma_rad;
  const double sb2 = cfg_.initial_bias_sigma_radps * cfg_.initial_bias_sigma_radps;
  if (cfg_.mode == FilterMode::kPaper) {
    P7_.setZero();
    const Matrix4x3d X = xiMatrix(q_);
    P7_.topLeftCorner<4, 4>() = 0.25 * st2 * X * X.transpose();
    P7_.bottomRightCorner<3, 3>() = sb2 * Eigen::Matrix3d::Identity();
  } else {
    P6_.setZero();
    P6_.topLeftCorner<3, 3>() = st2 * Eigen::Matrix3d::Identity();
    P6_.bottomRightCorner<3, 3>() = sb2 * Eigen::Matrix3d::Identity();
  }
  afterStep();
  initialized_ = true;
  last_t_ns_ = s.t_ns;
  last_gyro_radps_ = s.gyro_radps;
  refreshEstimate(s.t_ns);
}

void GyroBiasCorrector::restartAttitude(const Eigen::Vector3d& acc, double gap_s) {
  const Eigen::Matrix3d Pb =
      biasCovariance() + sigma_bw_density_ * sigma_bw_density_ * gap_s * Eigen::Matrix3d::Identity();
  q_ = tiltFromAccelerometer(acc);
  const double st2 = cfg_.initial_tilt_sigma_rad * cfg_.initial_tilt_sigma_rad;
  if (cfg_.mode == FilterMode::kPaper) {
    P7_.setZero();
    const Matrix4x3d X = xiMatrix(q_);
    P7_.topLeftCorner<4, 4>() = 0.25 * st2 * X * X.transpose();
    P7_.bottomRightCorner<3, 3>() = Pb;
  } else {
    P6_.setZero();
    P6_.topLeftCorner<3, 3>() = st2 * Eigen::Matrix3d::Identity();
    P6_.bottomRightCorner<3, 3>() = Pb;
  }
  afterStep();
}

void GyroBiasCorrector::propagate(const Eigen::Vector3d& gyro, double dt) {
  if (dt <= 0.0) return;
  const Eigen::Vector3d w_hat = gyro - b_;
  const double qg = sigma_g_density_ * sigma_g_density_;    // (rad/s)^2/Hz
  const double qb = sigma_bw_density_ * sigma_bw_density_;  // (rad/s^2)^2/Hz
  if (cfg_.mode == FilterMode::kPaper) {
    Vector7d x;
    x << q_, b_;
    const Matrix7d G = paperTransitionJacobian(x, gyro, dt);  // eq. (12)
    // Gyro white noise enters like the rate: dq'/dn = dq'/dw (rate noise of
    // variance qg/dt over the step), the bias walks with qb*dt.
    const Matrix4x3d Jw = integrateQuaternionRateJacobian(q_, w_hat, dt);
    Matrix7d Q = Matrix7d::Zero();
    Q.topLeftCorner<4, 4>() = (qg / dt) * Jw * Jw.transpose();
    Q.bottomRightCorner<3, 3>() = qb * dt * Eigen::Matrix3d::Identity();
    q_ = integrateQuaternion(q_, w_hat, dt);  // eq. (9), closed form
    P7_ = G * P7_ * G.transpose() + Q;
    symmetrize(P7_);
  } else {
    const Matrix6d F = errorStateTransition(w_hat, dt);
    Matrix6d Q = Matrix6d::Zero();
    Q.topLeftCorner<3, 3>() = qg * dt * Eigen::Matrix3d::Identity();
    Q.bottomRightCorner<3, 3>() = qb * dt * Eigen::Matrix3d::Identity();
    q_ = integrateQuaternion(q_, w_hat, dt);
    q_.normalize();
    P6_ = F * P6_ * F.transpose() + Q;
    symmetrize(P6_);
  }
}

void GyroBiasCorrector::gravityUpdate(const Eigen::Vector3d& acc, double sigma) {
  // Measurement z (eq. (10)): the specific force, scaled to |g| when
  // normalize_accel (its magnitude carries no attitude information and is
  // corrupted by accelerometer bias/scale and vertical acceleration).
  const Eigen::Vector3d z = cfg_.normalize_accel ? Eigen::Vector3d(cfg_.gravity_mps2 * acc.normalized()) : acc;
  const Eigen::Matrix3d R = sigma * sigma * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d h = predictedGravity(q_, cfg_.gravity_mps2);  // C(q_I_G) g
  const Eigen::Vector3d e = z - h;                                    // residual, eq. (10)
  if (cfg_.mode == FilterMode::kPaper) {
    const Matrix3x7d H = paperMeasurementJacobian(q_, cfg_.gravity_mps2);
    const Eigen::Matrix3d S = H * P7_ * H.transpose() + R;
    const Eigen::Matrix<double, 7, 3> K = P7_ * H.transpose() * S.inverse();  // eq. (14)
    Vector7d x;
    x << q_, b_;
    x += K * e;
    q_ = x.head<4>();
    b_ = x.tail<3>();
    josephUpdate<7, 3>(P7_, H, R, K);
  } else {
    // h(q) = (I - [dtheta]x) C(q_hat) g = h_hat + [h_hat]x dtheta.
    Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
    H.leftCols<3>() = skew(h);
    const Eigen::Matrix3d S = H * P6_ * H.transpose() + R;
    const Eigen::Matrix<double, 6, 3> K = P6_ * H.transpose() * S.inverse();
    const Eigen::Matrix<double, 6, 1> dx = K * e;
    q_ = (JplQuaternion::fromSmallAngle(dx.head<3>()) * JplQuaternion(q_)).coeffs();
    b_ += dx.tail<3>();
    josephUpdate<6, 3>(P6_, H, R, K);
  }
}

void GyroBiasCorrector::staticUpdate(const Eigen::Vector3d& gyro, const Eigen::Vector3d& sigma) {
  // At rest the true rate is zero (earth rate, 7e-5 rad/s, is far below the
  // targets), so z = gyro = b_g + n with h = b_g, H = [0 I].
  const Eigen::Matrix3d R = sigma.cwiseAbs2().asDiagonal();
  const Eigen::Vector3d e = gyro - b_;
  if (cfg_.mode == FilterMode::kPaper) {
    Matrix3x7d H = Matrix3x7d::Zero();
    H.rightCols<3>().setIdentity();
    const Eigen::Matrix3d S = H * P7_ * H.transpose() + R;
    const Eigen::Matrix<double, 7, 3> K = P7_ * H.transpose() * S.inverse();
    Vector7d x;
    x << q_, b_;
    x += K * e;
    q_ = x.head<4>();
    b_ = x.tail<3>();
    josephUpdate<7, 3>(P7_, H, R, K);
  } else {
    Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
    H.rightCols<3>().setIdentity();
    const Eigen::Matrix3d S = H * P6_ * H.transpose() + R;
    const Eigen::Matrix<double, 6, 3> K = P6_ * H.transpose() * S.inverse();
    const Eigen::Matrix<double, 6, 1> dx = K * e;
    q_ = (JplQuaternion::fromSmallAngle(dx.head<3>()) * JplQuaternion(q_)).coeffs();
    b_ += dx.tail<3>();
    josephUpdate<6, 3>(P6_, H, R, K);
  }
}

void GyroBiasCorrector::afterStep() {
  if (cfg_.mode == FilterMode::kPaper) {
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
    P7_ = Jx * P7_ * Jx.transpose();
    symmetrize(P7_);
  } else if (cfg_.marginalize_yaw) {
    // World yaw error = the component of dtheta (in I) along gravity. It is
    // never measured and does not feed back into tilt (in the world frame
    // dtheta_dot = -C^T db has no attitude coupling), so dropping it from the
    // covariance is the exact marginal of [tilt, db]: M = diag(I - u u^T, I).
    const Eigen::Vector3d u = predictedGravity(q_, 1.0).normalized();
    Matrix6d M = Matrix6d::Identity();
    M.topLeftCorner<3, 3>() -= u * u.transpose();
    P6_ = M * P6_ * M.transpose();
    symmetrize(P6_);
  }
}

void GyroBiasCorrector::refreshEstimate(int64_t t_ns) {
  estimate_.t_ns = t_ns;
  estimate_.bias_radps = b_;
  estimate_.covariance_radps2 = biasCovariance();
  const double max_sigma = estimate_.covariance_radps2.diagonal().cwiseMax(0.0).cwiseSqrt().maxCoeff();
  estimate_.valid = initialized_ && b_.allFinite() && max_sigma < cfg_.valid_sigma_radps;
}

ObservabilityReport GyroBiasCorrector::observability() const {
  ObservabilityReport r;
  r.gravity_dir_I = predictedGravity(q_, 1.0).normalized();
  const Eigen::Matrix3d Pb = biasCovariance();
  r.sigma_radps = Pb.diagonal().cwiseMax(0.0).cwiseSqrt();
  const Eigen::Vector3d& u = r.gravity_dir_I;
  r.sigma_along_gravity_radps = std::sqrt(std::max(0.0, u.dot(Pb * u)));
  const Eigen::Matrix3d Ph =
      (Eigen::Matrix3d::Identity() - u * u.transpose()) * Pb * (Eigen::Matrix3d::Identity() - u * u.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Ph);
  r.sigma_max_horizontal_radps = std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
  for (int i = 0; i < 3; ++i) {
    if (r.sigma_radps(i) < cfg_.converged_sigma_radps) {
      r.axis[i] = AxisStatus::kConverged;
    } else if (std::abs(u(i)) > std::sqrt(0.5) && !last_static_) {
      r.axis[i] = AxisStatus::kUnobservable;  // within 45 deg of gravity: the accelerometer cannot see it
    } else {
      r.axis[i] = AxisStatus::kConverging;
    }
  }
  return r;
}

}  // namespace lmsckf::bias

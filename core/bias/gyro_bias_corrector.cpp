#include "bias/gyro_bias_corrector.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "bias/attitude_kinematics.h"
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
}  // namespace

GyroBiasCorrector::GyroBiasCorrector(const GyroBiasConfig& config, const ImuCalibration& imu)
    : cfg_(config),
      sigma_bw_density_(imu.gyro_random_walk * config.bias_walk_scale),
      nominal_dt_s_(1.0 / (imu.rate_hz > 0 ? imu.rate_hz : 200.0)),
      window_(samplesFor(config.stillness.window_s, imu.rate_hz > 0 ? imu.rate_hz : 200.0),
              samplesFor(config.lowpass_window_s, imu.rate_hz > 0 ? imu.rate_hz : 200.0), nominal_dt_s_),
      rest_(config),
      filter_(AttitudeBiasFilter::create(config, imu.gyro_noise_density * config.gyro_noise_scale, sigma_bw_density_)) {
}

GyroBiasCorrector::GyroBiasCorrector(const GyroBiasCorrector& o)
    : cfg_(o.cfg_),
      sigma_bw_density_(o.sigma_bw_density_),
      nominal_dt_s_(o.nominal_dt_s_),
      window_(o.window_),
      rest_(o.rest_),
      filter_(o.filter_->clone()),
      initialized_(o.initialized_),
      last_t_ns_(o.last_t_ns_),
      last_gyro_radps_(o.last_gyro_radps_),
      estimate_(o.estimate_),
      counters_(o.counters_),
      last_static_(o.last_static_),
      last_gravity_(o.last_gravity_),
      last_warning_(o.last_warning_) {}

GyroBiasCorrector& GyroBiasCorrector::operator=(const GyroBiasCorrector& o) {
  if (this != &o) *this = GyroBiasCorrector(o);
  return *this;
}

GyroBiasCorrector::~GyroBiasCorrector() = default;

ImuSample GyroBiasCorrector::compensate(const ImuSample& s) const {
  ImuSample out = s;
  out.gyro_radps -= estimate_.bias_radps;
  return out;
}

SampleResult GyroBiasCorrector::addImu(const ImuSample& s) {
  ++counters_.samples_in;
  last_static_ = last_gravity_ = false;
  SampleResult dropped = SampleResult::kAccepted;
  if (!validate(s, dropped)) return dropped;
  if (!initialized_) {
    window_.push(s);
    initialize(s);
    return SampleResult::kInitialized;
  }
  const double dt = toSeconds(s.t_ns - last_t_ns_);
  if (dt > cfg_.max_gap_s) {
    restartAfterGap(s, dt);
    return SampleResult::kGap;
  }
  step(s, dt);
  return SampleResult::kAccepted;
}

bool GyroBiasCorrector::validate(const ImuSample& s, SampleResult& dropped) {
  std::ostringstream os;
  if (!s.gyro_radps.allFinite() || !s.acc_mps2.allFinite()) {
    ++counters_.dropped_non_finite;
    os << "IMU sample t_ns=" << s.t_ns << " has a non-finite value: dropped";
    dropped = SampleResult::kDroppedNonFinite;
  } else if (initialized_ && s.t_ns <= last_t_ns_) {
    ++counters_.dropped_out_of_order;
    os << "IMU sample t_ns=" << s.t_ns << " is not after the last one (" << last_t_ns_ << "): dropped";
    dropped = SampleResult::kDroppedOutOfOrder;
  } else {
    return true;
  }
  last_warning_ = os.str();
  return false;
}

void GyroBiasCorrector::initialize(const ImuSample& s) {
  const double sb2 = cfg_.initial_bias_sigma_radps * cfg_.initial_bias_sigma_radps;
  filter_->setBias(Eigen::Vector3d::Zero());
  filter_->restart(s.acc_mps2, sb2 * Eigen::Matrix3d::Identity());
  initialized_ = true;
  finishSample(s);
}

void GyroBiasCorrector::restartAfterGap(const ImuSample& s, double gap_s) {
  // The rate over the gap is unknown: do not integrate across it. Keep the
  // bias (inflated by its random walk), restart the attitude from gravity.
  ++counters_.gaps;
  std::ostringstream os;
  os << "IMU gap of " << gap_s << " s before t_ns=" << s.t_ns << " (max_gap_s " << cfg_.max_gap_s
     << "): attitude restarted from the accelerometer";
  last_warning_ = os.str();
  window_.clear();
  window_.push(s);
  rest_.reset();
  const Eigen::Matrix3d Pb =
      biasCovariance() + sigma_bw_density_ * sigma_bw_density_ * gap_s * Eigen::Matrix3d::Identity();
  filter_->restart(s.acc_mps2, Pb);
  finishSample(s);
}

void GyroBiasCorrector::step(const ImuSample& s, double dt) {
  ++counters_.accepted;
  // Rate held over [t_{k-1}, t_k]: the mean of both readings (midpoint).
  if (dt > 0.0) filter_->propagate(0.5 * (last_gyro_radps_ + s.gyro_radps), dt);
  window_.push(s);
  const StillnessReport rest = detectStillness(window_.samples(), s.t_ns, cfg_.stillness, cfg_.gravity_mps2);
  zeroRateStep(s, rest);
  gravityStep(s, window_.stats(), rest);
  filter_->afterStep();
  finishSample(s);
}

void GyroBiasCorrector::zeroRateStep(const ImuSample& s, const StillnessReport& rest) {
  const bool candidate = cfg_.static_update && rest.still && rateAgreesWithBias(rest);
  if (!rest_.update(candidate, rest)) return;
  // Rest is detected (and counted) always; its information is capped.
  if (biasCovariance().diagonal().cwiseMax(0.0).cwiseSqrt().maxCoeff() >= cfg_.static_min_bias_sigma_radps)
    filter_->zeroRateUpdate(s.gyro_radps, rest.gyro_axis_std_radps.cwiseMax(cfg_.static_sigma_min_radps));
  ++counters_.static_updates;
  last_static_ = true;
}

void GyroBiasCorrector::gravityStep(const ImuSample& s, const MotionStats& st, const StillnessReport& rest) {
  // Gravity gate on the short moving averages (per-sample values are
  // dominated by rotor vibration, ~1 m/s^2 std on EuRoC).
  const double norm_err = std::abs(st.acc_lp_mps2.norm() - cfg_.gravity_mps2);
  const double rate = (st.gyro_lp_radps - filter_->bias()).norm();
  if (norm_err >= cfg_.gate_acc_norm_tol_mps2) {
    ++counters_.gate_rejected_norm;
  } else if (rate >= cfg_.gate_gyro_max_radps) {
    ++counters_.gate_rejected_rate;
  } else if (st.jerk_lp_mps3 >= cfg_.gate_jerk_max_mps3) {
    ++counters_.gate_rejected_jerk;
  } else {
    // Measurement z (eq. (10)): the specific force, scaled to |g| when
    // normalize_accel (its magnitude carries no attitude information and is
    // corrupted by accelerometer bias/scale and vertical acceleration).
    const Eigen::Vector3d z =
        cfg_.normalize_accel ? Eigen::Vector3d(cfg_.gravity_mps2 * s.acc_mps2.normalized()) : s.acc_mps2;
    filter_->gravityUpdate(z, std::max(cfg_.acc_sigma_min_mps2, rest.acc_axis_std_mps2.mean()));
    ++counters_.gravity_updates;
    last_gravity_ = true;
  }
}

bool GyroBiasCorrector::rateAgreesWithBias(const StillnessReport& rest) const {
  const Eigen::Vector3d var_b = biasCovariance().diagonal().cwiseMax(0.0);
  const Eigen::Vector3d& b = filter_->bias();
  const double n = static_cast<double>(std::max(1, rest.samples));
  for (int i = 0; i < 3; ++i) {
    const double sd = std::sqrt(var_b(i) + rest.gyro_axis_std_radps(i) * rest.gyro_axis_std_radps(i) / n);
    if (std::abs(rest.mean_gyro_radps(i) - b(i)) >= cfg_.static_rate_nsigma * sd + cfg_.static_rate_tol_radps)
      return false;
  }
  return true;
}

void GyroBiasCorrector::finishSample(const ImuSample& s) {
  last_t_ns_ = s.t_ns;
  last_gyro_radps_ = s.gyro_radps;
  estimate_.t_ns = s.t_ns;
  estimate_.bias_radps = filter_->bias();
  estimate_.covariance_radps2 = biasCovariance();
  const double max_sigma = estimate_.covariance_radps2.diagonal().cwiseMax(0.0).cwiseSqrt().maxCoeff();
  estimate_.valid = initialized_ && estimate_.bias_radps.allFinite() && max_sigma < cfg_.valid_sigma_radps;
}

ObservabilityReport GyroBiasCorrector::observability() const {
  ObservabilityReport r;
  r.gravity_dir_I = predictedGravity(filter_->attitude(), 1.0).normalized();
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

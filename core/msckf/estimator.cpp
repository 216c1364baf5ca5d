#include "msckf/estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "common/math.h"
#include "msckf/augmentation.h"
#include "msckf/initialization.h"

namespace lmsckf::msckf {

namespace {

bool finite(const ImuSample& s) {
  return s.gyro_radps.allFinite() && s.acc_mps2.allFinite();
}

double focalLength(const StereoCalibration& c) {
  return c.cam0.model.fu() > 0.0 ? c.cam0.model.fu() : 458.0;
}
}  // namespace

Estimator::Estimator(const StereoCalibration& calibration, const MsckfConfig& config)
    : calib_(calibration),
      config_(config),
      noise_(imuNoiseFrom(calibration.imu, config)),
      g_G_(gravityVector(config.gravity_mps2)),
      visual_(config, calibration.T_C1_C0(), focalLength(calibration)),
      dynamic_(config, config.pixel_noise_px / focalLength(calibration), calibration.T_C1_C0(), calibration.T_C0_I()),
      gyro_bias_(config),
      health_(config) {
  const Eigen::Isometry3d T_C0_I = calib_.T_C0_I();
  extrinsics_.q_C0_I = JplQuaternion::fromRotationMatrix(T_C0_I.linear());
  extrinsics_.p_I_C0 = -T_C0_I.linear().transpose() * T_C0_I.translation();
  T_B_I_ = calib_.imu.T_B_I;
  status_.message = "waiting for IMU data";
}

bool Estimator::rejectInput(const std::string& what) {
  ++status_.rejected_inputs;
  status_.last_error = what;
  return false;
}

void Estimator::addImu(const ImuSample& s) {
  if (!finite(s)) {
    rejectInput("imu: non-finite sample at t_ns=" + std::to_string(s.t_ns));
    return;
  }
  if (have_imu_ && s.t_ns <= last_imu_t_ns_) {
    rejectInput("imu: time not increasing (" + std::to_string(s.t_ns) + " <= " + std::to_string(last_imu_t_ns_) + ")");
    return;
  }
  have_imu_ = true;
  last_imu_t_ns_ = s.t_ns;
  ++status_.imu_samples;
  history_imu_.add(s);
  const double history_s = config_.dynamic_init.enabled
                               ? std::max(config_.stillness.window_s, config_.dynamic_init.window_s + 0.1)
                               : config_.stillness.window_s;
  history_imu_.dropBefore(s.t_ns - toNanoseconds(history_s + 0.2));
  // A sample the filter has already passed (a frame's IMU time was extrapolated beyond the last sample, e.g.
  // stamp + t_d with t_d > 0) is not integrated again.
  if (!initialized_ || s.t_ns <= x_.imu.t_ns) return;
  pending_imu_.add(s);
  integrateNominal(rate_state_, rate_prev_, s, g_G_);
  rate_prev_ = s;
}

void Estimator::addGyroBias(const GyroBiasEstimate& e) {
  if (!e.bias_radps.allFinite() || !e.covariance_radps2.allFinite() ||
      (e.covariance_radps2.diagonal().array() <= 0.0).any()) {
    rejectInput("gyro_bias: non-finite value or non-positive covariance at t_ns=" + std::to_string(e.t_ns));
    return;
  }
  if (bias_ && e.t_ns < bias_->t_ns) {
    rejectInput("gyro_bias: time going backwards at t_ns=" + std::to_string(e.t_ns));
    return;
  }
  if (e.valid) bias_ = e;
}

bool Estimator::propagateTo(int64_t t_ns) {
  // The last *received* sample: prev_imu_ may be a sample extrapolated to the previous frame, and
  // measuring from it would let a chain of frames 50 ms apart extrapolate through an IMU gap.
  const int64_t last = have_imu_ ? last_imu_t_ns_ : prev_imu_.t_ns;
  if (last < t_ns - toNanoseconds(config_.max_imu_extrapolation_s))
    return rejectInput("features: IMU lags the frame at t_ns=" + std::to_string(t_ns) + " by " +
                       std::to_string(toSeconds(t_ns - last)) + " s");
  // The IMU block is propagated per sample; the IMU-clone cross covariance
  // once per frame with the product of the transition matrices.
  Matrix21d Phi_total = Matrix21d::Identity();
  while (!pending_imu_.empty() && pending_imu_.front().t_ns <= t_ns) {
    Phi_total = propagateImuBlock(x_, prev_imu_, pending_imu_.front(), noise_, g_G_, config_.observability_constraint) *
                Phi_total;
    prev_imu_ = pending_imu_.front();
    pending_imu_.popFront();
  }
  if (prev_imu_.t_ns < t_ns) {
    ImuSample end = pending_imu_.empty() ? prev_imu_ : interpolateImu(prev_imu_, pending_imu_.front(), t_ns);
    end.t_ns = t_ns;
    Phi_total = propagateImuBlock(x_, prev_imu_, end, noise_, g_G_, config_.observability_constraint) * Phi_total;
    prev_imu_ = end;
  }
  applyToCrossCovariance(x_, Phi_total);
  return true;
}

void Estimator::startFilter(const ImuState& imu_in, const Eigen::MatrixXd& P) {
  ImuState imu = imu_in;
  imu.q_I_G_null = imu.q_I_G;
  imu.v_G_I_null = imu.v_G_I;
  imu.p_G_I_null = imu.p_G_I;
  x_ = FilterState();
  x_.imu = imu;
  x_.P = P;
  // t_d restarts from its configured value: a diverged filter's estimate is not trusted.
  if (config_.time_offset.enabled)
    x_.addParam(kTimeOffsetBlock, Eigen::VectorXd::Constant(1, config_.time_offset.initial_s),
                Eigen::MatrixXd::Constant(1, 1, std::pow(config_.time_offset.prior_sigma_s, 2)));
  visual_.reset();
  prev_imu_ = history_imu_.sampleAt(imu.t_ns);
  pending_imu_.clear();
  for (const ImuSample& s : history_imu_)
    if (s.t_ns > imu.t_ns) pending_imu_.add(s);
  initialized_ = true;
  health_.reset();
  status_.initialized = true;
  status_.init_t_ns = imu.t_ns;
  reportTimeOffset();
  resetImuRateState();
}

int64_t Estimator::imuTimeOf(int64_t t_ns) const {
  const ParamBlock* td = x_.param(kTimeOffsetBlock);
  return t_ns + toNanoseconds(td ? td->value(0) : config_.time_offset.initial_s);
}

void Estimator::reportTimeOffset() {
  const int i = x_.paramIndex(kTimeOffsetBlock);
  status_.time_offset_s = i >= 0 ? x_.param(kTimeOffsetBlock)->value(0) : config_.time_offset.initial_s;
  status_.time_offset_sigma_s = i >= 0 ? std::sqrt(std::max(x_.P(i, i), 0.0)) : 0.0;
}

void Estimator::initializeAt(const ImuState& imu_in) {
  ImuState imu = imu_in;
  imu.q_C0_I = extrinsics_.q_C0_I;
  imu.p_I_C0 = extrinsics_.p_I_C0;
  startFilter(imu, initialCovariance(imu, config_, std::nullopt, config_.init_sigma_velocity_mps));
  status_.message = "initialized from a given state";
  status_.init_mode = "given";
}

void Estimator::tryInitialize(int64_t t_ns) {
  if (!have_imu_ || last_imu_t_ns_ < t_ns - toNanoseconds(config_.max_imu_extrapolation_s)) {
    status_.message = "waiting for IMU data up to the frame";
    return;
  }
  const StillnessReport rep = detectStillness(history_imu_, t_ns, config_.stillness, config_.gravity_mps2);
  std::optional<GyroBiasEstimate> bias;
  if (config_.gyro_bias_fusion != GyroBiasFusion::kOff && bias_ && bias_->valid) bias = bias_;
  if (!rep.still) {
    // Static initialization is preferred: the dynamic one is tried only once the still detector has a full
    // window and says "moving".
    if (tryDynamicInitialize(rep, bias)) return;
    status_.message = "not initialized, waiting for a still window: " + rep.reason + status_.message;
    if (config_.dynamic_init.enabled && !rep.enough_data)
      status_.message += "; dynamic init: waiting for a full window";
    return;
  }
  // The IMU cannot tell still from constant velocity; the images can: a window "still" by the IMU in which
  // the alignment finds the platform moving starts the filter in motion.
  moving_by_vision_ = false;
  if (tryDynamicInitialize(rep, bias, config_.dynamic_init.max_still_speed_mps)) return;
  if (moving_by_vision_) {
    status_.message = "not initialized: still by the IMU but moving in the images; " + status_.message;
    return;
  }
  ImuState imu;
  Eigen::MatrixXd P;
  staticInitialState(rep, t_ns, config_, extrinsics_, bias, imu, P);
  startFilter(imu, P);
  if (bias) gyro_bias_.markUsed(bias->t_ns);
  std::ostringstream os;
  os << "initialized (static, acc std " << rep.acc_std_mps2 << " m/s^2, gyro std " << rep.gyro_std_radps
     << " rad/s, gyro bias from " << (bias ? "the corrector" : "the still window") << ")";
  status_.message = os.str();
  status_.init_mode = "static";
  reinit_anchor_.reset();
}

bool Estimator::tryDynamicInitialize(const StillnessReport& still, const std::optional<GyroBiasEstimate>& bias,
                                     double min_speed_mps) {
  status_.message.clear();
  if (!config_.dynamic_init.enabled || !still.enough_data) return false;
  const DynamicInitResult r = dynamic_.solve(history_imu_, bias, reinit_anchor_, extrinsics_);
  if (!r.ok) {
    status_.message = "dynamic init: " + r.reason;
    // Moving at constant velocity: neither start (the still detector would take it for still).
    moving_by_vision_ = r.constant_velocity && r.speed_mps > config_.dynamic_init.max_still_speed_mps;
    return false;
  }
  if (r.speed_mps <= min_speed_mps) return false;
  const bool reinit = reinit_anchor_.has_value();
  startFilter(r.imu, r.P);
  // A state at the window's first frame (replay_window, first start): the filter runs through the window's
  // older frames now; the caller processes the newest (the current frame).
  if (!recent_frames_.empty() && r.imu.t_ns < recent_frames_.back().t_ns) {
    for (const FeatureFrame& f : recent_frames_) {
      if (f.t_ns < r.imu.t_ns) continue;
      // A reset during the replay re-initializes at the newest frame: nothing older is left to process.
      if (f.t_ns >= recent_frames_.back().t_ns || !initialized_ || f.t_ns < x_.imu.t_ns) break;
      processFrame(f);
    }
    if (!initialized_) return false;
  }
  if (bias) gyro_bias_.markUsed(bias->t_ns);
  ++status_.dynamic_inits;
  if (reinit) ++status_.reinits_in_motion;
  status_.init_mode = "dynamic";
  status_.init_flags = r.reason;
  status_.message = std::string(reinit ? "re-initialized in motion" : "initialized") + " (dynamic: " + r.summary() +
                    (r.anchored ? ", world frame continued" : "") + ")";
  reinit_anchor_.reset();
  return true;
}

void Estimator::rememberGoodState() {
  WorldAnchor a;
  a.t_ns = x_.imu.t_ns;
  a.R_G_I = x_.imu.R_I_G().transpose();
  a.p_G_I = x_.imu.p_G_I;
  a.P_pos = x_.P.block<3, 3>(kPos, kPos);
  const Eigen::Matrix3d P_th_G = a.R_G_I * x_.P.block<3, 3>(kTheta, kTheta) * a.R_G_I.transpose();
  a.yaw_sigma_rad = std::sqrt(std::max(P_th_G(2, 2), 0.0));
  last_good_ = a;
}

void Estimator::forceReset(const std::string& reason) {
  ++status_.divergences;
  status_.last_divergence = reason;
  onlineReset(reason);
}

void Estimator::onlineReset(const std::string& reason) {
  if (!config_.reset_on_divergence) return;
  ++status_.resets;
  const ImuState& s = x_.imu;
  const bool state_finite = s.q_I_G.coeffs().allFinite() && s.p_G_I.allFinite() && s.v_G_I.allFinite() &&
                            s.b_g.allFinite() && s.b_a.allFinite();
  // The world frame can continue from the last good state only through IMU without a hole since then; after
  // an IMU gap the online reset below keeps the pose instead.
  const bool imu_continuous = !last_good_ || history_imu_.empty() ||
                              history_imu_.longestSpacingNs(last_good_->t_ns, history_imu_.back().t_ns) <=
                                  toNanoseconds(config_.max_imu_extrapolation_s);
  if (config_.dynamic_init.enabled && imu_continuous &&
      !detectStillness(history_imu_, last_frame_t_ns_, config_.stillness, config_.gravity_mps2).still) {
    // Moving: start over in motion from the last window of frames; the world frame continues at the last
    // good state (its yaw and position). Until that succeeds there is no output.
    initialized_ = false;
    status_.initialized = false;
    x_ = FilterState();
    visual_.reset();
    pending_imu_.clear();
    reinit_anchor_ = last_good_;
    tryInitialize(last_frame_t_ns_);
    if (!initialized_)
      status_.message = "reset after divergence (" + reason + "): re-initializing in motion; " + status_.message;
    return;
  }
  if (!state_finite) {
    // Nothing to keep: start over from a still window.
    initialized_ = false;
    status_.initialized = false;
    x_ = FilterState();
    visual_.reset();
    pending_imu_.clear();
    status_.message = "reset after divergence (" + reason + "): waiting for a still window";
    return;
  }
  // Online reset: keep the pose (continuity of the trajectory and of the world
  // frame), drop the window and the correlations, re-open the covariance.
  ImuState r = s;
  const StillnessReport still = detectStillness(history_imu_, s.t_ns, config_.stillness, config_.gravity_mps2);
  if (still.still || r.v_G_I.norm() > config_.max_velocity_mps) r.v_G_I.setZero();
  if (r.b_g.norm() > 0.1) r.b_g = (bias_ && bias_->valid) ? bias_->bias_radps : Eigen::Vector3d::Zero();
  if (r.b_a.norm() > 1.0) r.b_a.setZero();
  if (still.still) r.b_g = still.mean_gyro_radps;
  MsckfConfig wide = config_;
  wide.init_sigma_roll_pitch_rad = std::max(config_.init_sigma_roll_pitch_rad, 0.05);
  wide.init_sigma_yaw_rad = std::max(config_.init_sigma_yaw_rad, 0.01);
  const double vel_sigma = still.still ? config_.init_sigma_velocity_mps : 1.0;
  const Eigen::MatrixXd P = initialCovariance(r, wide, std::nullopt, vel_sigma);
  const int64_t keep_t = r.t_ns;
  // startFilter rebuilds pending samples from the history: keep those newer than the state.
  startFilter(r, P);
  prev_imu_ = history_imu_.sampleAt(keep_t);
  status_.message = "online reset after divergence: " + reason;
  status_.init_mode = "online reset";
}

void Estimator::resetImuRateState() {
  rate_state_ = x_.imu;
  rate_prev_ = prev_imu_;
  for (const ImuSample& s : pending_imu_) {
    integrateNominal(rate_state_, rate_prev_, s, g_G_);
    rate_prev_ = s;
  }
}

std::optional<OdometryEstimate> Estimator::addFeatures(const FeatureFrame& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  if (have_frame_ && frame.t_ns <= last_frame_t_ns_) {
    rejectInput("features: time not increasing (" + std::to_string(frame.t_ns) +
                " <= " + std::to_string(last_frame_t_ns_) + ")");
    return std::nullopt;
  }
  const int64_t t = frame.t_ns;
  if (config_.dynamic_init.enabled) {
    dynamic_.addFrame(frame);
    if (config_.dynamic_init.replay_window) {
      recent_frames_.push_back(frame);
      while (recent_frames_.front().t_ns < t - toNanoseconds(config_.dynamic_init.window_s + 0.5))
        recent_frames_.pop_front();
    }
  }
  if (!initialized_) {
    tryInitialize(t);
    if (!initialized_) {
      have_frame_ = true;
      last_frame_t_ns_ = t;
      return std::nullopt;
    }
  }
  std::optional<OdometryEstimate> out = processFrame(frame);
  if (!out) return out;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  total_ms_ += ms;
  status_.last_frame_ms = ms;
  status_.mean_frame_ms = total_ms_ / static_cast<double>(status_.frames);
  status_.max_frame_ms = std::max(status_.max_frame_ms, ms);
  return out;
}

std::optional<OdometryEstimate> Estimator::processFrame(const FeatureFrame& frame) {
  const int64_t t = frame.t_ns;
  // The clone is the pose at the frame's IMU time stamp + t_d. The IMU is propagated towards it, but not past
  // the last IMU sample beyond the stamp (a frame is released once the IMU reaches its stamp,
  // pipeline/ordered_inputs.h: a positive t_d would extrapolate the IMU, and the samples arriving next would be
  // lost); the rest, and a capture time before the state (a negative t_d right after an initialization at the
  // stamp), is bridged in the clone by the camera's motion (CloneTiming).
  const int64_t t_capture = imuTimeOf(t);
  const int64_t t_reach = std::max(t, have_imu_ ? last_imu_t_ns_ : t);
  if (!propagateTo(std::max(std::min(t_capture, t_reach), x_.imu.t_ns))) return std::nullopt;
  have_frame_ = true;
  last_frame_t_ns_ = t;
  ++status_.frames;

  std::optional<CloneTiming> timing;
  if (const int i = x_.paramIndex(kTimeOffsetBlock); i >= 0 || t_capture != x_.imu.t_ns)
    timing = CloneTiming{prev_imu_.gyro_radps - x_.imu.b_g, toSeconds(t_capture - x_.imu.t_ns), i};
  augmentState(x_, t, timing);
  const FrameTracks tracks = visual_.addObservations(frame);
  if (tracks.dropped > 0)
    rejectInput("features: " + std::to_string(tracks.dropped) +
                " non-finite observations dropped at t_ns=" + std::to_string(t));

  gyro_bias_.update(x_, bias_);
  const UpdateStats stats = visual_.update(x_, tracks);
  status_.last_update = stats;
  status_.total_features_used += static_cast<uint64_t>(stats.used);
  status_.total_chi2_rejects += static_cast<uint64_t>(stats.chi2_rejected);
  status_.total_triangulation_failures += static_cast<uint64_t>(stats.triangulation_failed);

  const std::string why = health_.check(x_, stats);
  if (!why.empty()) {
    ++status_.divergences;
    status_.last_divergence = why;
    onlineReset(why);
    if (!initialized_) return std::nullopt;
  } else {
    rememberGoodState();
  }
  reportTimeOffset();
  status_.window_size = static_cast<int>(x_.clones.size());
  status_.map_features = static_cast<int>(visual_.features().size());
  resetImuRateState();
  return toOdometry(x_.imu, prev_imu_);
}

std::optional<OdometryEstimate> Estimator::imuRatePose() const {
  if (!initialized_) return std::nullopt;
  return toOdometry(rate_state_, rate_prev_);
}

OdometryEstimate Estimator::toOdometry(const ImuState& s, const ImuSample& last_imu) const {
  OdometryEstimate o;
  o.t_ns = s.t_ns;
  const Eigen::Matrix3d R_I_G = s.R_I_G();
  const Eigen::Matrix3d R_G_I = R_I_G.transpose();
  const Eigen::Isometry3d T_I_B = T_B_I_.inverse();
  const Eigen::Matrix3d R_I_B = T_I_B.linear(), R_B_I = R_I_B.transpose();
  const Eigen::Vector3d p_I_B = T_I_B.translation();
  o.p_W_B = s.p_G_I + R_G_I * p_I_B;
  o.q_W_B_hamilton = Eigen::Quaterniond(R_G_I * R_I_B).normalized();
  const Eigen::Vector3d w_I = last_imu.gyro_radps - s.b_g;
  o.v_B_mps = R_B_I * (R_I_G * s.v_G_I + w_I.cross(p_I_B));
  o.w_B_radps = R_B_I * w_I;

  // Pose: dp_B = dp - R_G_I [p_I_B]x dtheta; rotation perturbation in W: dphi = R_G_I dtheta.
  const Eigen::Matrix<double, kImuDim, kImuDim> P = x_.P.topLeftCorner<kImuDim, kImuDim>();
  Eigen::Matrix<double, 6, kImuDim> Jp = Eigen::Matrix<double, 6, kImuDim>::Zero();
  Jp.block<3, 3>(0, kPos).setIdentity();
  Jp.block<3, 3>(0, kTheta) = -R_G_I * skew(p_I_B);
  Jp.block<3, 3>(3, kTheta) = R_G_I;
  o.pose_covariance = Jp * P * Jp.transpose();
  // Twist: dv_B = R_B_I (R_I_G dv + [R_I_G v]x dtheta); dw_B = -R_B_I db_g (+ gyro noise).
  Eigen::Matrix<double, 6, kImuDim> Jt = Eigen::Matrix<double, 6, kImuDim>::Zero();
  Jt.block<3, 3>(0, kVel) = R_B_I * R_I_G;
  Jt.block<3, 3>(0, kTheta) = R_B_I * skew(R_I_G * s.v_G_I);
  Jt.block<3, 3>(3, kBg) = -R_B_I;
  o.twist_covariance = Jt * P * Jt.transpose();
  o.twist_covariance.bottomRightCorner<3, 3>().diagonal().array() += noise_.gyro_var * calib_.imu.rate_hz;
  return o;
}

}  // namespace lmsckf::msckf

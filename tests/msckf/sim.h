#pragma once
// A small feature-level stereo-inertial simulator for the MSCKF tests:
// random landmarks on the walls of a room, a smooth analytic trajectory
// (still, then a smooth ramp into sinusoidal motion), an IMU computed from the
// analytic derivatives plus white noise and constant biases, and tracks
// projected into the EuRoC stereo calibration with pixel noise.
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "common/feature_frame.h"
#include "common/types.h"
#include "dataset/calibration.h"
#include "synth/random.h"

namespace lmsckf::msckf::test {

struct SimConfig {
  double duration_s = 20.0;
  double still_s = 0.0;  ///< still at the start
  double ramp_s = 2.0;   ///< smooth ramp from still into full motion; <= 0: full motion from t = 0
  double phase_s = 0.0;  ///< the sinusoids start at this phase (a start in the middle of the motion)
  double motion_scale = 1.0;
  double rotation_scale = 1.0;                                      ///< amplitudes of the attitude sinusoids
  double angular_rate_scale = 1.0;                                  ///< frequencies of the attitude sinusoids
  Eigen::Vector3d constant_velocity_mps = Eigen::Vector3d::Zero();  ///< added to the motion from t = 0
  double imu_rate_hz = 200.0;
  double cam_rate_hz = 20.0;
  double pixel_noise_px = 1.0;
  bool imu_noise = true;
  int landmarks = 1500;
  int max_features = 150;
  double track_end_probability = 0.05;  ///< per frame: tracker loses the track
  Eigen::Vector3d b_g = Eigen::Vector3d(0.002, -0.003, 0.001);
  Eigen::Vector3d b_a = Eigen::Vector3d(0.02, -0.01, 0.03);
  double outlier_fraction = 0.0;  ///< share of observations moved by outlier_px
  double outlier_px = 20.0;
  /// Camera-IMU time offset t_d: a frame captured at IMU time t is stamped t - t_d (stamp + t_d = IMU time).
  /// The observations do not depend on it, only the stamps do.
  double time_offset_s = 0.0;
  unsigned seed = 7;
};

struct Truth {
  double t_s = 0.0;
  Eigen::Matrix3d R_G_I = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_G_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_G_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_I = Eigen::Vector3d::Zero();
};

class Simulator {
 public:
  Simulator(const SimConfig& cfg, const StereoCalibration& calib) : cfg_(cfg), calib_(calib), rng_(cfg.seed) {
    makeLandmarks();
    makeImu();
    makeFrames();
  }

  /// Ground truth at time t (s): analytic position/orientation and derivatives.
  Truth truth(double t) const {
    const double tau = t - cfg_.still_s;
    double e = 0.0, de = 0.0, dde = 0.0;
    if (cfg_.ramp_s <= 0.0) {
      e = 1.0;
    } else if (tau > 0.0) {
      const double T = cfg_.ramp_s, u = std::min(tau / T, 1.0);
      if (u < 1.0) {  // smootherstep 6u^5 - 15u^4 + 10u^3
        e = u * u * u * (u * (6.0 * u - 15.0) + 10.0);
        de = 30.0 * u * u * (u - 1.0) * (u - 1.0) / T;
        dde = (120.0 * u * u * u - 180.0 * u * u + 60.0 * u) / (T * T);
      } else {
        e = 1.0;
      }
    }
    const double s = cfg_.motion_scale, tt = std::max(tau, 0.0) + cfg_.phase_s;
    // Position: p0 + e(t) f(t), f a sum of sines.
    const Eigen::Vector3d A(1.2 * s, 0.8 * s, 0.3 * s), w(0.7, 0.9, 1.3);
    Eigen::Vector3d f, df, ddf;
    for (int i = 0; i < 3; ++i) {
      f(i) = A(i) * std::sin(w(i) * tt);
      df(i) = A(i) * w(i) * std::cos(w(i) * tt);
      ddf(i) = -A(i) * w(i) * w(i) * std::sin(w(i) * tt);
    }
    Truth out;
    out.t_s = t;
    out.p_G_I = p0_ + e * f + cfg_.constant_velocity_mps * t;
    out.v_G_I = de * f + e * df + cfg_.constant_velocity_mps;
    out.a_G = dde * f + 2.0 * de * df + e * ddf;
    // Orientation: R = Rz(yaw) * R0 * Ry(pitch) * Rx(roll), angles = base + e g(t).
    const double r = s * cfg_.rotation_scale;
    const Eigen::Vector3d B(0.5 * r, 0.15 * r, 0.2 * r), wa = cfg_.angular_rate_scale * Eigen::Vector3d(0.5, 1.1, 0.8);
    Eigen::Vector3d ang = base_angles_, dang = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      const double g = B(i) * std::sin(wa(i) * tt), dg = B(i) * wa(i) * std::cos(wa(i) * tt);
      ang(i) += e * g;
      dang(i) = de * g + e * dg;
    }
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(ang(0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(ang(1), Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d Rx = Eigen::AngleAxisd(ang(2), Eigen::Vector3d::UnitX()).toRotationMatrix();
    out.R_G_I = Rz * R0_ * Ry * Rx;
    // w_I = vee(R^T dR/dt) = (R0 Ry Rx)^T e_z yaw' + (Ry Rx)^T e_y pitch' + Rx^T e_x roll'.
    out.w_I = (R0_ * Ry * Rx).transpose() * Eigen::Vector3d::UnitZ() * dang(0) +
              (Ry * Rx).transpose() * Eigen::Vector3d::UnitY() * dang(1) + Eigen::Vector3d::UnitX() * dang(2);
    return out;
  }

  /// Ground truth at a sensor stamp (ns).
  Truth truthAtStamp(int64_t t_ns) const { return truth(toSeconds(t_ns - t0_ns_)); }
  Eigen::Vector3d gravity() const { return Eigen::Vector3d(0.0, 0.0, -9.81); }

  const SimConfig& config() const { return cfg_; }
  std::vector<ImuSample> imu;
  std::vector<FeatureFrame> frames;
  std::vector<Truth> frame_truth;  ///< at the capture time (IMU clock), frames[i].t_ns + time_offset_s
  std::vector<Eigen::Vector3d> landmarks;

 private:
  void makeLandmarks() {
    // Walls of a room: x, y in [-5, 5], z in [-1, 3.5].
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double lo[3] = {-5.0, -5.0, -1.0}, hi[3] = {5.0, 5.0, 3.5};
    for (int i = 0; i < cfg_.landmarks; ++i) {
      const int face = static_cast<int>(u(rng_) * 6.0) % 6;
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) p(k) = lo[k] + (hi[k] - lo[k]) * u(rng_);
      p(face / 2) = (face % 2) ? hi[face / 2] : lo[face / 2];
      landmarks.push_back(p);
    }
  }

  void makeImu() {
    std::normal_distribution<double> n(0.0, 1.0);
    const auto draw = [&] { return n(rng_); };
    const double sg = cfg_.imu_noise ? calib_.imu.gyro_noise_density * std::sqrt(cfg_.imu_rate_hz) : 0.0;
    const double sa = cfg_.imu_noise ? calib_.imu.acc_noise_density * std::sqrt(cfg_.imu_rate_hz) : 0.0;
    const int64_t dt_ns = toNanoseconds(1.0 / cfg_.imu_rate_hz);
    for (int64_t t = 0; t <= toNanoseconds(cfg_.duration_s); t += dt_ns) {
      const Truth x = truth(toSeconds(t));
      ImuSample s;
      s.t_ns = t + t0_ns_;
      s.gyro_radps = x.w_I + cfg_.b_g + sg * synth::drawVector3(draw);
      s.acc_mps2 = x.R_G_I.transpose() * (x.a_G - gravity()) + cfg_.b_a + sa * synth::drawVector3(draw);
      imu.push_back(s);
    }
  }

  void makeFrames() {
    std::normal_distribution<double> n(0.0, 1.0);
    const auto draw = [&] { return n(rng_); };
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Eigen::Isometry3d T_C0_I = calib_.T_C0_I(), T_C1_I = calib_.T_C1_I();
    const double fu = calib_.cam0.model.fu(), sn = cfg_.pixel_noise_px / fu;
    std::vector<uint64_t> track_of(landmarks.size(), 0);  // 0 = not tracked
    std::vector<uint32_t> age(landmarks.size(), 0);
    uint64_t next_id = 1;
    const int64_t dt_ns = toNanoseconds(1.0 / cfg_.cam_rate_hz);
    for (int64_t t = dt_ns; t <= toNanoseconds(cfg_.duration_s) - dt_ns; t += dt_ns) {
      const Truth x = truth(toSeconds(t));
      FeatureFrame fr;
      fr.t_ns = t + t0_ns_ - toNanoseconds(cfg_.time_offset_s);
      const Eigen::Matrix3d R_I_G = x.R_G_I.transpose();
      auto project = [&](const Eigen::Isometry3d& T_C_I, const CameraCalibration& cam, const Eigen::Vector3d& p_G,
                         Eigen::Vector2d& xy, Eigen::Vector2d& uv) {
        const Eigen::Vector3d p_C = T_C_I * (R_I_G * (p_G - x.p_G_I));
        if (p_C.z() < 0.3) return false;
        xy = p_C.head<2>() / p_C.z();
        uv = Eigen::Vector2d(cam.model.fu() * xy.x() + cam.model.cu(), cam.model.fv() * xy.y() + cam.model.cv());
        return uv.x() > 5 && uv.y() > 5 && uv.x() < cam.model.width() - 5 && uv.y() < cam.model.height() - 5;
      };
      std::vector<size_t> visible;
      int live = 0;
      for (size_t i = 0; i < landmarks.size(); ++i) {
        Eigen::Vector2d xy = Eigen::Vector2d::Zero(), uv = xy;
        const bool vis = project(T_C0_I, calib_.cam0, landmarks[i], xy, uv);
        if (!vis || (track_of[i] && u(rng_) < cfg_.track_end_probability)) {
          track_of[i] = 0;
          age[i] = 0;
        }
        if (vis) visible.push_back(i);
        if (track_of[i]) ++live;
      }
      for (const size_t i : visible) {
        if (!track_of[i]) {
          if (live >= cfg_.max_features) continue;
          track_of[i] = next_id++;
          ++live;
        }
        FeatureObservation o;
        o.id = track_of[i];
        o.age = ++age[i];
        Eigen::Vector2d xy0 = Eigen::Vector2d::Zero(), uv0 = xy0, xy1 = xy0, uv1 = xy0;
        project(T_C0_I, calib_.cam0, landmarks[i], xy0, uv0);
        o.xy0_norm = xy0 + sn * synth::drawVector2(draw);
        o.uv0_px = uv0;
        o.has_cam1 = project(T_C1_I, calib_.cam1, landmarks[i], xy1, uv1);
        if (o.has_cam1) {
          o.xy1_norm = xy1 + sn * synth::drawVector2(draw);
          o.uv1_px = uv1;
        }
        if (cfg_.outlier_fraction > 0.0 && u(rng_) < cfg_.outlier_fraction) {
          const double a = 2.0 * M_PI * u(rng_);
          o.xy0_norm += cfg_.outlier_px / fu * Eigen::Vector2d(std::cos(a), std::sin(a));
        }
        fr.features.push_back(o);
      }
      frames.push_back(fr);
      frame_truth.push_back(x);
    }
  }

  SimConfig cfg_;
  StereoCalibration calib_;
  std::mt19937 rng_;
  int64_t t0_ns_ = 1000000000LL;  // sequences do not start at 0
  Eigen::Vector3d p0_ = Eigen::Vector3d(0.0, 0.0, 1.0);
  // EuRoC-like mounting: the IMU x axis points up, cam0 (along IMU z) looks horizontally along G x.
  Eigen::Matrix3d R0_ = (Eigen::Matrix3d() << 0, 0, 1, 0, -1, 0, 1, 0, 0).finished();
  Eigen::Vector3d base_angles_ = Eigen::Vector3d(0.0, 0.04, -0.03);  // yaw, pitch, roll
};

/// Feeds the simulator into the estimator in timestamp order; calls
/// on_frame(frame index, odometry or nullptr) after each frame.
template <typename Est, typename F>
void run(const Simulator& sim, Est& est, F on_frame, size_t first_frame = 0) {
  size_t k = 0;
  for (size_t i = first_frame; i < sim.frames.size(); ++i) {
    while (k < sim.imu.size() && sim.imu[k].t_ns <= sim.frames[i].t_ns) est.addImu(sim.imu[k++]);
    const auto odo = est.addFeatures(sim.frames[i]);
    on_frame(i, odo ? &*odo : nullptr);
  }
}

}  // namespace lmsckf::msckf::test

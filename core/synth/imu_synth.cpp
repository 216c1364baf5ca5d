#include "synth/imu_synth.h"

#include <cmath>
#include <random>

#include "synth/random.h"

namespace lmsckf::synth {

ImuSample idealImu(const SplineTrajectory& traj, const Eigen::Isometry3d& T_B_I, double t_s) {
  const TrajectoryState x = traj.evaluate(t_s);
  const Eigen::Matrix3d R_I_B = T_B_I.linear().transpose();
  const Eigen::Vector3d r_B = T_B_I.translation();  // lever arm p_B_I
  // Acceleration of the IMU point: a_B + dw x r + w x (w x r) (rigid body).
  const Eigen::Vector3d f_B = x.R_W_B.transpose() * (x.a_W_B - kGravityW) + x.dw_B_radps2.cross(r_B) +
                              x.w_B_radps.cross(x.w_B_radps.cross(r_B));
  ImuSample s;
  s.t_ns = traj.t0Ns() + static_cast<int64_t>(std::llround(t_s * 1e9));
  s.gyro_radps = R_I_B * x.w_B_radps;
  s.acc_mps2 = R_I_B * f_B;
  return s;
}

std::vector<SynthImuSample> synthesizeImu(const SplineTrajectory& traj, const Eigen::Isometry3d& T_B_I,
                                          const std::vector<int64_t>& stamps_ns, double rate_hz,
                                          const ImuNoiseConfig& cfg, uint64_t seed) {
  std::mt19937_64 rng(deriveSeed(seed, 0x1A1A));
  Gaussian<std::mt19937_64> gauss(rng);
  auto randomBias = [&](double lo, double hi) {
    Eigen::Vector3d b;
    for (int i = 0; i < 3; ++i) b(i) = uniform(rng, lo, hi) * ((rng() & 1ULL) ? 1.0 : -1.0);
    return b;
  };
  Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
  if (cfg.biases) {
    bg = randomBias(cfg.gyro_bias_min_radps, cfg.gyro_bias_max_radps);
    ba = randomBias(cfg.acc_bias_min_mps2, cfg.acc_bias_max_mps2);
  }
  const double dt = 1.0 / rate_hz;
  const double sg = cfg.gyro_noise_density * std::sqrt(rate_hz), sa = cfg.acc_noise_density * std::sqrt(rate_hz);
  const double sbg = cfg.gyro_random_walk * std::sqrt(dt), sba = cfg.acc_random_walk * std::sqrt(dt);
  auto g3 = [&]() { return drawVector3(gauss); };

  std::vector<SynthImuSample> out;
  out.reserve(stamps_ns.size());
  for (size_t k = 0; k < stamps_ns.size(); ++k) {
    if (k > 0 && cfg.biases) {
      bg += sbg * g3();
      ba += sba * g3();
    }
    const double t_s = static_cast<double>(stamps_ns[k] - traj.t0Ns()) * 1e-9;
    SynthImuSample s;
    s.imu = idealImu(traj, T_B_I, t_s);
    s.imu.t_ns = stamps_ns[k];
    s.gyro_bias_radps = bg;
    s.acc_bias_mps2 = ba;
    s.imu.gyro_radps += bg;
    s.imu.acc_mps2 += ba;
    if (cfg.noise) {
      s.imu.gyro_radps += sg * g3();
      s.imu.acc_mps2 += sa * g3();
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace lmsckf::synth

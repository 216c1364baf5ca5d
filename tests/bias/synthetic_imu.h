#pragma once
// Noise-free-attitude synthetic IMU for the bias tests: integrates a known
// angular rate (in I) finely, and emits gyro = w + b + n_g and
// acc = C(q_I_G) g + a_lin + n_a (specific force in I).
#include <Eigen/Core>
#include <functional>
#include <random>
#include <vector>

#include "bias/attitude_kinematics.h"
#include "common/types.h"
#include "synth/random.h"

namespace lmsckf::test {

struct SyntheticImuSpec {
  double rate_hz = 200.0;
  double duration_s = 20.0;
  Eigen::Vector3d bias_radps = Eigen::Vector3d(-0.0023, 0.0215, 0.0770);
  double gyro_sigma_radps = 2.4e-3;  ///< per sample
  double acc_sigma_mps2 = 0.03;      ///< per sample
  Eigen::Vector4d q0_I_G = Eigen::Vector4d(0, 0, 0, 1);
  std::function<Eigen::Vector3d(double)> rate_I = [](double) { return Eigen::Vector3d::Zero(); };
  /// Linear acceleration of the body in I (added to the specific force).
  std::function<Eigen::Vector3d(double)> lin_acc_I = [](double) { return Eigen::Vector3d::Zero(); };
  unsigned seed = 7;
};

inline std::vector<ImuSample> makeSyntheticImu(const SyntheticImuSpec& spec) {
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int n = static_cast<int>(spec.duration_s * spec.rate_hz);
  const double dt = 1.0 / spec.rate_hz;
  const int sub = 10;
  Eigen::Vector4d q = spec.q0_I_G;
  std::vector<ImuSample> out;
  out.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    ImuSample s;
    s.t_ns = 1'000'000'000LL + toNanoseconds(t);
    const Eigen::Vector3d w = spec.rate_I(t);
    const auto draw = [&] { return n01(rng); };
    s.gyro_radps = w + spec.bias_radps + spec.gyro_sigma_radps * synth::drawVector3(draw);
    s.acc_mps2 = bias::predictedGravity(q, 9.81) + spec.lin_acc_I(t) + spec.acc_sigma_mps2 * synth::drawVector3(draw);
    out.push_back(s);
    for (int j = 0; j < sub; ++j) q = bias::integrateQuaternion(q, spec.rate_I(t + (j + 0.5) * dt / sub), dt / sub);
    q.normalize();
  }
  return out;
}

}  // namespace lmsckf::test

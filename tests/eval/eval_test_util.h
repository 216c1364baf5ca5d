#pragma once
// Synthetic trajectories with known answers for the evaluation tests.
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "eval/trajectory.h"
#include "synth/random.h"

namespace lmsckf::eval::test {

/// A 3D figure-of-eight-ish flight with changing roll/pitch/yaw, 100 Hz.
inline Trajectory makeFlight(size_t n = 2000, int64_t dt_ns = 10'000'000) {
  Trajectory t;
  for (size_t k = 0; k < n; ++k) {
    const double s = 0.01 * static_cast<double>(k);
    StampedPose p;
    p.t_ns = 1'000'000'000 + static_cast<int64_t>(k) * dt_ns;
    p.p_W_B = Eigen::Vector3d(3.0 * std::sin(0.5 * s), 2.0 * std::sin(s), 1.0 + 0.5 * std::cos(0.3 * s));
    p.q_W_B_hamilton = Eigen::AngleAxisd(0.4 * s, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(0.2 * std::sin(s), Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(0.3 * std::cos(0.7 * s), Eigen::Vector3d::UnitX());
    t.push_back(p);
  }
  return t;
}

/// est = T applied to gt: p_est = s R p + t, R_est = R R_gt.
inline Trajectory transformed(const Trajectory& gt, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                              double s = 1.0) {
  Trajectory out = gt;
  for (StampedPose& p : out) {
    p.p_W_B = s * R * p.p_W_B + t;
    p.q_W_B_hamilton = Eigen::Quaterniond(R * p.q_W_B_hamilton.toRotationMatrix());
  }
  return out;
}

/// Adds position noise of exactly `radius_m` in a random direction per pose.
inline void addSphericalNoise(Trajectory& t, double radius_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (StampedPose& p : t) p.p_W_B += radius_m * synth::drawVector3([&] { return n(rng); }).normalized();
}

}  // namespace lmsckf::eval::test

#include "common/stillness.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace lmsckf {

StillnessConfig StillnessConfig::fromYaml(const ConfigNode& n, const StillnessConfig& defaults) {
  StillnessConfig c = defaults;
  n.readInRange("window_s", c.window_s, 0.02, 10.0);
  n.readInRange("block_s", c.block_s, 0.0, 1.0);
  n.readInRange("max_acc_std_mps2", c.max_acc_std_mps2, 0.0, 50.0);
  n.readInRange("max_gyro_std_radps", c.max_gyro_std_radps, 0.0, 10.0);
  n.readInRange("max_gyro_mean_radps", c.max_gyro_mean_radps, 0.0, 10.0);
  n.readInRange("max_gravity_error_mps2", c.max_gravity_error_mps2, 0.0, 10.0);
  n.readInRange("max_tilt_change_rad", c.max_tilt_change_rad, 0.0, 1.0);
  if (c.block_s > 0.5 * c.window_s) n.fail("block_s", "must be at most half of window_s (the spread needs blocks)");
  n.finish();
  return c;
}

namespace {
/// Per-axis spread (population std) of a set of vectors, two-pass.
Eigen::Vector3d axisSpread(const std::vector<Eigen::Vector3d>& v) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& x : v) m += x;
  m /= static_cast<double>(v.size());
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  for (const auto& x : v) ss += (x - m).cwiseAbs2();
  return (ss / static_cast<double>(v.size())).cwiseSqrt();
}
}  // namespace

StillnessReport detectStillness(const ImuBuffer& imu, int64_t t_end_ns, const StillnessConfig& config,
                                double gravity_mps2) {
  StillnessReport rep;
  const int64_t window_ns = toNanoseconds(config.window_s);
  const int64_t t_begin = t_end_ns - window_ns;
  // The statistics are computed on whatever part of the window the buffer holds (users weight measurements by
  // them from the first sample on); the verdict needs the whole window.
  const bool covered = !imu.empty() && imu.front().t_ns <= t_begin + window_ns / 20;
  const int64_t block_ns = config.block_s > 0.0 ? std::max<int64_t>(1, toNanoseconds(config.block_s)) : 0;
  std::vector<Eigen::Vector3d> block_acc, block_gyro, window_acc;
  Eigen::Vector3d sa = Eigen::Vector3d::Zero(), sg = Eigen::Vector3d::Zero();
  Eigen::Vector3d ba = Eigen::Vector3d::Zero(), bg = Eigen::Vector3d::Zero();
  int nb = 0;
  int64_t block = -1;
  auto closeBlock = [&] {
    if (nb == 0) return;
    block_acc.push_back(ba / nb);
    block_gyro.push_back(bg / nb);
    ba.setZero();
    bg.setZero();
    nb = 0;
  };
  for (std::size_t i = imu.upperBound(t_begin); i < imu.size() && imu[i].t_ns <= t_end_ns; ++i) {
    const ImuSample& s = imu[i];
    // Without blocks every sample is its own block.
    const int64_t b = block_ns > 0 ? (s.t_ns - t_begin - 1) / block_ns : block + 1;
    if (b != block) closeBlock(), block = b;
    sa += s.acc_mps2;
    sg += s.gyro_radps;
    ba += s.acc_mps2;
    bg += s.gyro_radps;
    window_acc.push_back(s.acc_mps2);
    ++nb;
  }
  closeBlock();
  const int n = static_cast<int>(window_acc.size());
  rep.samples = n;
  if (n == 0) {
    rep.reason = "no IMU samples in the still window";
    return rep;
  }
  rep.mean_acc_mps2 = sa / n;
  rep.mean_gyro_radps = sg / n;
  rep.acc_axis_std_mps2 = axisSpread(block_acc);
  rep.gyro_axis_std_radps = axisSpread(block_gyro);
  rep.acc_std_mps2 = rep.acc_axis_std_mps2.norm();
  rep.gyro_std_radps = rep.gyro_axis_std_radps.norm();
  Eigen::Vector3d a_first = Eigen::Vector3d::Zero(), a_second = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) (i < n / 2 ? a_first : a_second) += window_acc[static_cast<std::size_t>(i)];
  if (a_first.norm() > 0 && a_second.norm() > 0)
    rep.tilt_change_rad = std::atan2(a_first.cross(a_second).norm(), a_first.dot(a_second));

  if (!covered) {
    std::ostringstream os;
    os << "waiting for " << config.window_s << " s of IMU data";
    rep.reason = os.str();
    return rep;
  }
  if (n < 10 || block_acc.size() < 3) {
    rep.reason = "too few IMU samples in the still window";
    return rep;
  }
  rep.enough_data = true;
  std::ostringstream why;
  if (config.max_acc_std_mps2 > 0 && rep.acc_std_mps2 > config.max_acc_std_mps2)
    why << "moving: acc std " << rep.acc_std_mps2 << " > " << config.max_acc_std_mps2 << " m/s^2; ";
  if (config.max_gyro_std_radps > 0 && rep.gyro_std_radps > config.max_gyro_std_radps)
    why << "moving: gyro std " << rep.gyro_std_radps << " > " << config.max_gyro_std_radps << " rad/s; ";
  if (config.max_gyro_mean_radps > 0 && rep.mean_gyro_radps.norm() > config.max_gyro_mean_radps)
    why << "rotating: mean gyro " << rep.mean_gyro_radps.norm() << " rad/s; ";
  if (config.max_gravity_error_mps2 > 0 &&
      std::fabs(rep.mean_acc_mps2.norm() - gravity_mps2) > config.max_gravity_error_mps2)
    why << "accelerating: |mean acc| " << rep.mean_acc_mps2.norm() << " m/s^2; ";
  if (config.max_tilt_change_rad > 0 && rep.tilt_change_rad >= config.max_tilt_change_rad)
    why << "tilting: " << rep.tilt_change_rad << " rad between the window halves; ";
  rep.reason = why.str();
  rep.still = rep.reason.empty();
  return rep;
}

}  // namespace lmsckf

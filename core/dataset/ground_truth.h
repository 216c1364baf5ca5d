#pragma once
// Ground-truth trajectories: EuRoC state_groundtruth_estimate0/data.csv (17
// columns: ns, p, q(w x y z), v, gyro bias, accel bias) or TUM text
// ("t[s] tx ty tz qx qy qz qw"). Body frame B in world W, z up.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace lmsckf {

/// One ground-truth pose of the body B in the world W (m, s), with velocity and biases when the file has them.
struct GroundTruthSample {
  int64_t t_ns = 0;
  Eigen::Vector3d p_W_B = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_W_B_hamilton = Eigen::Quaterniond::Identity();  ///< Hamilton: v_W = q * v_B
  Eigen::Vector3d v_W_B = Eigen::Vector3d::Zero();                     ///< only when hasVelocityAndBiases
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_bias_mps2 = Eigen::Vector3d::Zero();
};

/// A ground-truth trajectory (EuRoC state_groundtruth_estimate0 CSV or TUM).
struct GroundTruth {
  std::vector<GroundTruthSample> samples;  ///< strictly increasing t_ns
  bool has_velocity_and_biases = false;    ///< EuRoC CSV yes, TUM no
  std::string source;
};

/// Reads either format (decided by content: comma-separated 17 columns, or
/// whitespace-separated 8 columns). Throws InputError with file and line.
GroundTruth loadGroundTruth(const std::string& file);
/// Writes TUM format (seconds, 9 decimals).
void writeTum(const std::string& file, const std::vector<GroundTruthSample>& poses);

}  // namespace lmsckf

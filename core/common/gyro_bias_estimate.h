#pragma once
// Gyro-bias corrector -> tracker / backend.
#include <Eigen/Core>
#include <cstdint>

namespace lmsckf {

/// The corrector's gyro bias b_g at one time: the corrected rate is the raw gyro reading minus bias_radps.
struct GyroBiasEstimate {
  int64_t t_ns = 0;                                      ///< time of the last IMU sample the estimate includes, ns
  Eigen::Vector3d bias_radps = Eigen::Vector3d::Zero();  ///< in the IMU frame
  Eigen::Matrix3d covariance_radps2 = Eigen::Matrix3d::Identity() * 1e-2;  ///< (rad/s)^2
  bool valid = false;                                                      ///< converged well enough to be used
};

}  // namespace lmsckf

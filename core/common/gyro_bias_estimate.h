#pragma once
// Gyro-bias corrector -> tracker / backend.
#include <Eigen/Core>
#include <cstdint>

namespace lmsckf {

struct GyroBiasEstimate {
  int64_t t_ns = 0;
  Eigen::Vector3d bias_radps = Eigen::Vector3d::Zero();                    ///< in the IMU frame
  Eigen::Matrix3d covariance_radps2 = Eigen::Matrix3d::Identity() * 1e-2;  ///< (rad/s)^2
  bool valid = false;                                                      ///< converged well enough to be used
};

}  // namespace lmsckf

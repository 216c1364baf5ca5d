#pragma once
// Backend output, in nav_msgs/Odometry conventions: pose of the body (IMU)
// frame B in the world W; twist expressed in B.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace lmsckf {

/// The backend's state at one time, as published on the odometry topic.
struct OdometryEstimate {
  int64_t t_ns = 0;                                                    ///< time of the filter state, ns
  Eigen::Vector3d p_W_B = Eigen::Vector3d::Zero();                     ///< position of B in W, m
  Eigen::Quaterniond q_W_B_hamilton = Eigen::Quaterniond::Identity();  ///< Hamilton: v_W = q * v_B
  Eigen::Vector3d v_B_mps = Eigen::Vector3d::Zero();                   ///< linear velocity in B
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero();                 ///< angular velocity in B
  /// Pose covariance, ROS order [x y z rotX rotY rotZ], rotation as a
  /// perturbation of the body frame in W.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Identity();
  /// Twist covariance, ROS order [vx vy vz wx wy wz] in B.
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

}  // namespace lmsckf

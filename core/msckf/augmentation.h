#pragma once
// State augmentation (Mourikis & Roumeliotis 2007, eq. 14-16): a clone of the
// cam0 pose at every stereo frame, P <- [I; J] P [I; J]^T. With a time offset
// block the clone is the pose at the true capture time stamp + t_d and J has a
// column for t_d (OpenVINS' StateHelper::augment_clone; Li & Mourikis 2014).
#include <Eigen/Core>
#include <optional>

#include "msckf/state.h"

namespace lmsckf::msckf {

/// The cam0 pose implied by the IMU state: R_C0_G = R_C0_I R_I_G,
/// p_G_C0 = p_G_I + R_I_G^T p_I_C0.
CamState cloneFromImu(const ImuState& imu, int64_t t_ns);

/// d(clone error) / d(IMU error), 6 x 21 (the clone depends on the IMU
/// state only; its Jacobian wrt older clones is zero).
Eigen::Matrix<double, kCloneDim, kImuDim> cloneJacobian(const ImuState& imu);

/// The time offset's column of the augmentation: where t_d is in P and the
/// IMU's bias-corrected angular rate w_I (rad/s, in I) at the state time.
struct TimeOffsetColumn {
  int index = -1;  ///< covariance row of the 1-D t_d block
  Eigen::Vector3d w_I = Eigen::Vector3d::Zero();
};

/// d(clone error) / d(t_d error), 6 x 1: how the cam0 pose moves with the
/// capture time, [R_C0_I w_I; v_G_I + R_I_G^T (w_I x p_I_C0)] (the camera's
/// angular rate in C0 and its velocity in G). Times a clone's measurement
/// Jacobian it is the image-plane velocity of the feature.
Eigen::Matrix<double, kCloneDim, 1> cloneTimeOffsetJacobian(const ImuState& imu, const Eigen::Vector3d& w_I);

/// Appends the clone of the current IMU pose with stamp t_ns (must be newer
/// than every clone; the frame stamp, the IMU state may be at t_ns + t_d) and
/// grows the covariance. With `time_offset`, the clone's error also depends on
/// the t_d error: the clone stands for the pose at the true capture time.
void augmentState(FilterState& x, int64_t t_ns, const std::optional<TimeOffsetColumn>& time_offset = std::nullopt);

/// Removes a clone and its covariance rows/columns.
void removeClone(FilterState& x, int64_t t_ns);

}  // namespace lmsckf::msckf
